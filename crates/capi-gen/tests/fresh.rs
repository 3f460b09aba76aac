//! The committed `crates/capi/src/models.rs` is what `dronegen-capi-gen`
//! writes from today's registry, and `crates/capi/include/dronegen.h`
//! what cbindgen writes from today's sources: by the digests of its inputs
//! and text (without the feature `cbindgen`, as `make test` runs it), and
//! with the feature, regenerated and compared.

use std::path::Path;

use dronegen_capi_gen::{PATHS, REFRESH, check_header, models_rs};

fn committed(path: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(path),
    )
    .unwrap_or_default()
}

#[test]
fn the_committed_c_library_files_are_fresh() {
    let fresh = models_rs().expect("the generator runs");
    assert!(
        committed(PATHS[0]) == fresh,
        "{} is not up to date, run `{REFRESH}`",
        PATHS[0]
    );
    if let Err(message) = check_header(&committed(PATHS[1]), &fresh) {
        panic!("{message}");
    }
}

#[test]
fn the_header_check_refuses_a_hand_edit_and_a_changed_input() {
    let (models, header) = (committed(PATHS[0]), committed(PATHS[1]));
    let edited = header.replacen("DRONEGEN_OK = 0", "DRONEGEN_OK = 7", 1);
    assert_ne!(edited, header, "the header declares DRONEGEN_OK = 0");
    let error = check_header(&edited, &models).expect_err("a hand edit");
    assert!(
        error.contains("edited by hand") && error.contains(REFRESH),
        "{error}"
    );
    let changed = format!("{models}\n// one more line\n");
    let error = check_header(&header, &changed).expect_err("a changed models.rs");
    assert!(
        error.contains("not up to date") && error.contains(REFRESH),
        "{error}"
    );
}

#[test]
fn models_rs_is_deterministic() {
    assert_eq!(
        models_rs().expect("the generator runs"),
        models_rs().expect("the generator runs")
    );
}

#[test]
fn every_model_of_the_registry_has_its_functions_in_the_header() {
    let header = committed(PATHS[1]);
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

/// With cbindgen compiled in: the header regenerated, byte for byte, twice.
#[cfg(feature = "cbindgen")]
#[test]
fn the_header_is_what_cbindgen_writes() {
    let fresh = dronegen_capi_gen::artifacts().expect("the generator runs");
    assert!(
        committed(PATHS[1]) == fresh.header,
        "{} is not up to date, run `{REFRESH}`",
        PATHS[1]
    );
    let again = dronegen_capi_gen::artifacts().expect("the generator runs");
    assert_eq!(
        fresh.header, again.header,
        "cbindgen's output is deterministic"
    );
}
