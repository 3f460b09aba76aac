//! No input makes the library panic: every number of the fixture, replaced
//! in turn by values at the edges, gives either a valid IR (which then
//! emits, lists, prints symbolically and evaluates) or an error.

use crate::common;

use serde_json::{Value, json};

/// Paths (as JSON pointers) of every number in `value`.
fn number_paths(value: &Value, path: String, out: &mut Vec<String>) {
    match value {
        Value::Number(_) => out.push(path),
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                number_paths(item, format!("{path}/{i}"), out);
            }
        }
        Value::Object(map) => {
            for (key, item) in map {
                number_paths(item, format!("{path}/{key}"), out);
            }
        }
        _ => {}
    }
}

#[test]
fn edge_values_everywhere_give_results_or_errors() {
    let original = common::example_value();
    let mut paths = Vec::new();
    number_paths(&original, String::new(), &mut paths);
    assert!(paths.len() > 200, "{}", paths.len());
    let replacements = [
        json!(0),
        json!(1),
        json!(2),
        json!(45),
        json!(u64::MAX),
        json!(-1),
        json!(0.5),
    ];
    let (mut accepted, mut rejected) = (0, 0);
    for path in &paths {
        for replacement in &replacements {
            let mut value = original.clone();
            if let Some(slot) = value.pointer_mut(path) {
                *slot = replacement.clone();
            }
            let text = value.to_string();
            match dronegen_emit::parse(&text, "edge.json") {
                Err(error) => {
                    assert!(error.to_string().starts_with("edge.json: "), "{error}");
                    rejected += 1;
                }
                Ok(ir) => {
                    dronegen_emit::emit(&ir).unwrap();
                    for function in ir.functions() {
                        dronegen_emit::listing(&ir, function.name()).unwrap();
                        dronegen_emit::symbolic(&ir, function.name()).unwrap();
                        let inputs: Vec<Vec<f64>> = function
                            .inputs()
                            .iter()
                            .map(|i| vec![0.5; i.len()])
                            .collect();
                        let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
                        dronegen_emit::evaluate(function, &slices).unwrap();
                    }
                    accepted += 1;
                }
            }
        }
    }
    assert!(
        accepted > 0 && rejected > 0,
        "{accepted} accepted, {rejected} rejected"
    );
}
