//! The committed `crates/capi/src/models.rs` and
//! `crates/capi/include/dronegen.h` are what `dronegen-capi-gen` writes
//! from today's registry and sources.

use std::path::Path;

#[test]
fn the_committed_c_library_files_are_fresh() {
    let artifacts = dronegen_capi_gen::artifacts().expect("the generator runs");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut stale = Vec::new();
    for (path, fresh) in dronegen_capi_gen::PATHS
        .iter()
        .zip([&artifacts.models_rs, &artifacts.header])
    {
        let committed = std::fs::read_to_string(root.join(path)).unwrap_or_default();
        if committed != *fresh {
            stale.push(*path);
        }
    }
    assert!(
        stale.is_empty(),
        "{} not up to date, run `{}`",
        stale.join(" and "),
        dronegen_capi_gen::REFRESH
    );
}

#[test]
fn the_generator_is_deterministic() {
    let first = dronegen_capi_gen::artifacts().expect("the generator runs");
    let second = dronegen_capi_gen::artifacts().expect("the generator runs");
    assert_eq!(first.models_rs, second.models_rs);
    assert_eq!(first.header, second.header);
}

#[test]
fn every_model_of_the_registry_has_its_functions_in_the_header() {
    let header = dronegen_capi_gen::artifacts()
        .expect("the generator runs")
        .header;
    for name in drone_dynamics::MODELS {
        for function in [
            "new",
            "free",
            "dynamics",
            "jacobians_into",
            "step_and_jacobians",
        ] {
            for suffix in ["", "_f32"] {
                let symbol = format!("dronegen_{name}_{function}{suffix}(");
                assert!(header.contains(&symbol), "dronegen.h lacks {symbol}");
            }
        }
        for function in ["default_params", "param_index", "a_sparsity", "b_sparsity"] {
            let symbol = format!("dronegen_{name}_{function}(");
            assert!(header.contains(&symbol), "dronegen.h lacks {symbol}");
        }
    }
}
