//! Prints the emitted Rust of an IR file; with `--listing FUNCTION` the
//! instruction listing of one function (its SSA, for debugging the emitter),
//! with `--compiled FUNCTION` the statements the Rust is printed from (the
//! optimized, lowered form), with `--symbolic FUNCTION` its symbolic view
//! (what the snapshots hold), with `--f32` the emitted Rust in single
//! precision.
//!
//! ```text
//! cargo run -p dronegen-emit --example emit -- generated/ir/quadrotor.json --listing dynamics
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!(
            "usage: emit IR.json [--listing FUNCTION | --compiled FUNCTION | --symbolic FUNCTION | --f32]"
        );
        return ExitCode::from(2);
    };
    let result = std::fs::read_to_string(path)
        .map_err(|e| format!("{path}: {e}"))
        .and_then(|json| dronegen_emit::parse(&json, path).map_err(|e| e.to_string()))
        .and_then(|ir| match args.get(1).map(String::as_str) {
            Some("--listing") => {
                let function = args.get(2).map_or("", String::as_str);
                dronegen_emit::listing(&ir, function).map_err(|e| e.to_string())
            }
            Some("--compiled") => {
                let function = args.get(2).map_or("", String::as_str);
                dronegen_emit::compiled_listing(
                    &ir,
                    function,
                    &dronegen_emit::EmitOptions::default(),
                )
                .map_err(|e| e.to_string())
            }
            Some("--symbolic") => {
                let function = args.get(2).map_or("", String::as_str);
                dronegen_emit::symbolic(&ir, function).map_err(|e| e.to_string())
            }
            Some("--f32") => {
                let options = dronegen_emit::EmitOptions {
                    scalar: dronegen_emit::Scalar::F32,
                    ..dronegen_emit::EmitOptions::default()
                };
                dronegen_emit::emit_with(&ir, &options).map_err(|e| e.to_string())
            }
            _ => dronegen_emit::emit(&ir).map_err(|e| e.to_string()),
        });
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
