//! Turns every `ir/*.json` into Rust in `OUT_DIR`, with `dronegen-emit`, and
//! writes `models.rs`, the module index that `src/lib.rs` includes, and
//! `model_types.rs`, the model types of the files whose IR `kind` has one,
//! their trait impls and the registry (`AnyModel`), printed by
//! `build/registry.rs` from the IR alone: the list of models is the IR
//! folder's, and nothing else.
//!
//! With the feature `f32`, each model is also emitted in single precision
//! (`MODEL_f32.rs`, indexed by `models_f32.rs`, with `model_types_f32.rs`:
//! the modules and types of `crate::f32`).
//!
//! Thin on purpose: the functions are the emitter library's, which tests
//! call without Cargo. A file is rewritten only when its contents change.

#[path = "build/registry.rs"]
mod registry;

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
    println!("cargo:rerun-if-changed=build");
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
    let mut irs = Vec::new();
    for file_name in ir_files(&ir_dir)? {
        let stem = file_name.trim_end_matches(".json");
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
        let types = registry::model_types(&irs, scalar)?;
        let name = match scalar {
            dronegen_emit::Scalar::F64 => "model_types.rs",
            dronegen_emit::Scalar::F32 => "model_types_f32.rs",
        };
        write(&out_dir.join(name), &types)?;
    }
    Ok(())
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
