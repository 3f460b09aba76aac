//! Shared by the integration tests: the hand-written fixture and ways to
//! break it.

#![allow(dead_code)]

use serde_json::Value;

/// The display name the fixture is parsed under.
pub const FILE: &str = "example.json";

/// The fixture's text.
pub const EXAMPLE: &str = include_str!("../fixtures/example.json");

/// The fixture as a JSON value, to mutate.
pub fn example_value() -> Value {
    serde_json::from_str(EXAMPLE).expect("the fixture is JSON")
}

/// The fixture parsed and validated.
pub fn example_ir() -> dronegen_emit::Ir {
    dronegen_emit::parse(EXAMPLE, FILE).expect("the fixture is a valid IR")
}

/// The fixture parsed after `edit`, which must leave it valid.
pub fn edited_ir(edit: impl FnOnce(&mut Value)) -> dronegen_emit::Ir {
    let mut value = example_value();
    edit(&mut value);
    let text = serde_json::to_string_pretty(&value).expect("serialisable");
    dronegen_emit::parse(&text, FILE).unwrap_or_else(|e| panic!("the edit broke the fixture: {e}"))
}

/// Parses the fixture after `edit`, expecting an error; returns its message
/// and the error.
pub fn broken(edit: impl FnOnce(&mut Value)) -> (String, dronegen_emit::EmitError) {
    let mut value = example_value();
    edit(&mut value);
    let text = serde_json::to_string_pretty(&value).expect("serialisable");
    match dronegen_emit::parse(&text, FILE) {
        Ok(_) => panic!("the edited fixture was accepted"),
        Err(error) => (error.to_string(), error),
    }
}

/// Function `index` of the fixture (0: `readme`, 1: `all_ops`).
pub fn function(value: &mut Value, index: usize) -> &mut Value {
    &mut value["functions"][index]
}

/// Instruction `id` of function `index`.
pub fn instruction(value: &mut Value, index: usize, id: usize) -> &mut Value {
    &mut value["functions"][index]["instructions"][id]
}

/// Deterministic xorshift inputs for every component of every input of
/// `function`, uniform in `[low, low + width)`, from the generator state `state`.
pub fn uniform_inputs(
    function: &dronegen_emit::ir::Function,
    mut state: u64,
    low: f64,
    width: f64,
) -> Vec<Vec<f64>> {
    function
        .inputs()
        .iter()
        .map(|input| {
            input
                .labels()
                .iter()
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    low + width * ((state >> 11) as f64 / (1u64 << 53) as f64)
                })
                .collect()
        })
        .collect()
}
