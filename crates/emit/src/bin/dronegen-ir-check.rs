//! `dronegen-ir-check FILE...`: parses each IR file with the emitter's one
//! validator and exits 1 on the first error, printed as one line. The
//! derivation (`codegen/artifacts.py`) runs it on every file it writes, so
//! the IR's rules live in Rust only.

use std::process::ExitCode;

fn main() -> ExitCode {
    let files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        eprintln!("usage: dronegen-ir-check FILE...");
        return ExitCode::from(2);
    }
    for file in &files {
        let text = match std::fs::read_to_string(file) {
            Ok(text) => text,
            Err(error) => {
                eprintln!("{file}: cannot read: {error}");
                return ExitCode::FAILURE;
            }
        };
        let name = std::path::Path::new(file)
            .file_name()
            .map_or_else(|| file.clone(), |n| n.to_string_lossy().into_owned());
        if let Err(error) = dronegen_emit::parse(&text, &name) {
            eprintln!("{error}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
