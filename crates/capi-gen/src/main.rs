//! `dronegen-capi-gen` (`make capi-header`, with the feature `cbindgen`):
//! writes `crates/capi/src/models.rs` and `crates/capi/include/dronegen.h`;
//! with `--check`, only reports whether they are what it would write.

use std::process::ExitCode;

fn main() -> ExitCode {
    let check = std::env::args().skip(1).any(|a| a == "--check");
    match run(check) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(check: bool) -> Result<(), String> {
    let artifacts = dronegen_capi_gen::artifacts()?;
    let root = dronegen_capi_gen::capi_dir().join("../..");
    let mut stale = Vec::new();
    for (path, text) in dronegen_capi_gen::PATHS
        .iter()
        .zip([&artifacts.models_rs, &artifacts.header])
    {
        let file = root.join(path);
        if std::fs::read_to_string(&file).ok().as_deref() == Some(text.as_str()) {
            continue;
        }
        if check {
            stale.push(*path);
        } else {
            std::fs::write(&file, text).map_err(|e| format!("{path}: {e}"))?;
            println!("wrote {path}");
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} not up to date, run `{}`",
            stale.join(" and "),
            dronegen_capi_gen::REFRESH
        ))
    }
}
