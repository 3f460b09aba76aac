//! Turns every `ir/*.json` into Rust in `OUT_DIR`, with `dronegen-emit`, and
//! writes `models.rs`, the module index that `src/lib.rs` includes, and
//! `registry.rs`, the rotor-speed models among them (which the typed layer
//! registers without a line per vehicle): the list of models is the IR
//! folder's, and nothing else. A model whose airframe
//! (its name without `_quat`) is a feature of this crate's `Cargo.toml`
//! (`hex_x`, ...) is compiled only with that feature, so a consumer builds
//! the vehicles it enables.
//!
//! With the feature `f32`, each model is also emitted in single precision
//! (`MODEL_f32.rs`, indexed by `models_f32.rs`, the modules of `crate::f32`).
//!
//! Thin on purpose: all logic lives in the emitter library, which tests call
//! without Cargo. A file is rewritten only when its contents change.

use std::path::{Path, PathBuf};
use std::{env, fs, process};

fn main() {
    if let Err(message) = run() {
        eprintln!("error: {message}");
        process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let manifest_dir = env::var_os("CARGO_MANIFEST_DIR").ok_or("CARGO_MANIFEST_DIR is not set")?;
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?);
    let ir_dir = Path::new(&manifest_dir).join("ir");
    println!("cargo:rerun-if-changed=ir");
    println!("cargo:rerun-if-changed=Cargo.toml");
    let options = dronegen_emit::EmitOptions {
        math_path: "crate::math".to_owned(),
        header: dronegen_emit::DEFAULT_HEADER.to_owned(),
        parameter_types: Some(dronegen_emit::ParameterTypes {
            error_type: "crate::ParamError".to_owned(),
            unknown_name: "crate::ParamError::UnknownName".to_owned(),
            constraint_type: "crate::Constraint".to_owned(),
            sample_type: "crate::Sample".to_owned(),
        }),
        optimization: dronegen_emit::Optimization::Full,
        scalar: dronegen_emit::Scalar::F64,
    };
    let manifest = fs::read_to_string(Path::new(&manifest_dir).join("Cargo.toml"))
        .map_err(|e| format!("generated/Cargo.toml: cannot read ({e})"))?;
    let optional = features(&manifest);
    let mut irs = Vec::new();
    for file_name in ir_files(&ir_dir)? {
        let stem = file_name.trim_end_matches(".json");
        let airframe = stem.strip_suffix("_quat").unwrap_or(stem);
        let enabled = |feature: &str| {
            env::var_os(format!("CARGO_FEATURE_{}", feature.to_ascii_uppercase())).is_some()
        };
        if optional.iter().any(|f| f == airframe) && !enabled(airframe) {
            continue;
        }
        println!("cargo:rerun-if-changed=ir/{file_name}");
        let display = format!("generated/ir/{file_name}");
        let json = fs::read_to_string(ir_dir.join(&file_name))
            .map_err(|e| format!("{display}: cannot read ({e}); run `make generate`"))?;
        let ir = dronegen_emit::parse(&json, &display).map_err(|e| e.to_string())?;
        if ir.model() != stem {
            return Err(format!(
                "{display}: declares model `{}`, expected `{stem}` (the file name)",
                ir.model()
            ));
        }
        for scalar in scalars() {
            let options = dronegen_emit::EmitOptions {
                math_path: match scalar {
                    dronegen_emit::Scalar::F64 => options.math_path.clone(),
                    dronegen_emit::Scalar::F32 => "crate::f32::math".to_owned(),
                },
                scalar,
                ..options.clone()
            };
            let code = dronegen_emit::emit_with(&ir, &options).map_err(|e| e.to_string())?;
            let file = dronegen_emit::emitted_file_stem(&ir, scalar);
            write(&out_dir.join(format!("{file}.rs")), &code)?;
        }
        irs.push(ir);
    }
    if irs.is_empty() {
        return Err("generated/ir has no *.json files; run `make generate`".to_owned());
    }
    let irs: Vec<&dronegen_emit::Ir> = irs.iter().collect();
    for scalar in scalars() {
        let index = dronegen_emit::module_index_for(&irs, scalar).map_err(|e| e.to_string())?;
        let name = match scalar {
            dronegen_emit::Scalar::F64 => "models.rs",
            dronegen_emit::Scalar::F32 => "models_f32.rs",
        };
        write(&out_dir.join(name), &index)?;
    }
    write(
        &out_dir.join("registry.rs"),
        &dronegen_emit::multirotor_registry(&irs),
    )
}

/// The precisions to emit: `f64` always, `f32` with the feature `f32`.
fn scalars() -> Vec<dronegen_emit::Scalar> {
    let mut scalars = vec![dronegen_emit::Scalar::F64];
    if env::var_os("CARGO_FEATURE_F32").is_some() {
        scalars.push(dronegen_emit::Scalar::F32);
    }
    scalars
}

fn write(path: &Path, contents: &str) -> Result<(), String> {
    dronegen_emit::write_if_changed(path, contents)
        .map(|_| ())
        .map_err(|e| format!("{}: cannot write ({e})", path.display()))
}

/// The names of the `[features]` table of a `Cargo.toml` (`name = [...]`
/// lines up to the next table).
fn features(manifest: &str) -> Vec<String> {
    manifest
        .lines()
        .map(str::trim)
        .skip_while(|line| *line != "[features]")
        .skip(1)
        .take_while(|line| !line.starts_with('['))
        .filter_map(|line| line.split_once('=').map(|(name, _)| name.trim()))
        .filter(|name| !name.is_empty() && !name.starts_with('#'))
        .map(str::to_owned)
        .collect()
}

/// The `*.json` file names of the IR folder, sorted.
fn ir_files(ir_dir: &Path) -> Result<Vec<String>, String> {
    let entries = fs::read_dir(ir_dir)
        .map_err(|e| format!("generated/ir: cannot list ({e}); run `make generate`"))?;
    let mut names = Vec::new();
    for entry in entries {
        let path = entry
            .map_err(|e| format!("generated/ir: cannot list ({e})"))?
            .path();
        if path.extension().is_some_and(|ext| ext == "json") {
            let name = path
                .file_name()
                .and_then(|s| s.to_str())
                .ok_or_else(|| format!("{}: the file name is not valid UTF-8", path.display()))?;
            names.push(name.to_owned());
        }
    }
    names.sort();
    Ok(names)
}
