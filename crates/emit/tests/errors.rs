//! Every error class, each triggered by a malformed copy of the fixture; the
//! messages name the file, the function and the instruction (or output,
//! input, non-zero) at fault.

mod common;

use common::{FILE, broken, function, instruction};
use dronegen_emit::{EmitError, EmitOptions};
use serde_json::{Value, json};

/// An edit that breaks the fixture.
type Edit = fn(&mut Value);

/// Asserts that `message` starts with the file and mentions each of `parts`.
fn assert_names(message: &str, parts: &[&str]) {
    assert!(
        message.starts_with(&format!("{FILE}: ")),
        "no file name in: {message}"
    );
    for part in parts {
        assert!(message.contains(part), "`{part}` missing from: {message}");
    }
}

#[test]
fn json_syntax_error_has_line_and_column() {
    let text = "{\n  \"format\": \"dronegen-ir\",\n  \"version\": 1,\n  oops\n}";
    let error = dronegen_emit::parse(text, FILE).unwrap_err();
    assert!(
        matches!(
            error,
            EmitError::Json {
                line: 4,
                column: 3,
                ..
            }
        ),
        "{error:?}"
    );
    assert_eq!(
        error.to_string(),
        "example.json: line 4, column 3: key must be a string"
    );
}

#[test]
fn json_of_another_shape_is_rejected() {
    let error = dronegen_emit::parse("[1, 2]", FILE).unwrap_err();
    assert_eq!(
        error.to_string(),
        "example.json: line 1, column 0: invalid type: sequence, expected a map"
    );
    let (message, _) = broken(|v| function(v, 0)["instructions"][2] = json!(7));
    assert_names(
        &message,
        &[
            "invalid type: integer `7`, expected an instruction object",
            "line ",
        ],
    );
}

#[test]
fn json_shape_error_names_the_unknown_field() {
    let (message, error) = broken(|v| function(v, 0)["extra"] = json!(1));
    assert!(matches!(error, EmitError::Json { .. }), "{error:?}");
    assert_names(&message, &["unknown field `extra`", "line "]);
}

#[test]
fn unknown_instruction_field_is_rejected() {
    let (message, error) = broken(|v| instruction(v, 0, 1)["comment"] = json!("hi"));
    assert!(matches!(error, EmitError::Json { .. }), "{error:?}");
    assert_names(&message, &["unknown field `comment`"]);
}

#[test]
fn unsupported_format() {
    let (message, error) = broken(|v| v["format"] = json!("casadi"));
    assert!(
        matches!(error, EmitError::UnsupportedFormat { .. }),
        "{error:?}"
    );
    assert_eq!(
        message,
        "example.json: unsupported format \"casadi\" (expected \"dronegen-ir\")"
    );
    let (_, error) = broken(|v| {
        v.as_object_mut().map(|o| o.remove("format"));
    });
    assert!(matches!(error, EmitError::UnsupportedFormat { ref found, .. } if found == "missing"));
}

#[test]
fn unsupported_version_is_reported_before_the_shape() {
    // A version-2 file may have other fields: the version is what is wrong.
    let (message, error) = broken(|v| {
        v["version"] = json!(2);
        v["new_field"] = json!(true);
    });
    assert!(
        matches!(error, EmitError::UnsupportedVersion { .. }),
        "{error:?}"
    );
    assert_eq!(
        message,
        "example.json: unsupported IR version 2 (this emitter reads version 1)"
    );
}

#[test]
fn unknown_op_is_rejected_by_name() {
    let (message, error) = broken(|v| instruction(v, 1, 17)["op"] = json!("erf"));
    assert!(
        matches!(
            error,
            EmitError::UnknownOp {
                instruction: 17,
                ..
            }
        ),
        "{error:?}"
    );
    assert_eq!(
        message,
        "example.json: function `all_ops`, instruction 17: unknown op `erf`"
    );
    // `output` is an exporter-side CasADi op, never an instruction of the IR.
    let (message, _) = broken(|v| instruction(v, 0, 3)["op"] = json!("output"));
    assert_names(
        &message,
        &["function `readme`", "instruction 3", "unknown op `output`"],
    );
}

#[test]
fn malformed_instructions() {
    let (message, error) = broken(|v| {
        instruction(v, 0, 0)
            .as_object_mut()
            .map(|o| o.remove("index"));
    });
    assert!(matches!(
        error,
        EmitError::MalformedInstruction { instruction: 0, .. }
    ));
    assert_names(
        &message,
        &["function `readme`", "instruction 0", "needs field `index`"],
    );

    let (message, _) = broken(|v| instruction(v, 0, 5)["args"] = json!([0]));
    assert_names(
        &message,
        &["instruction 5", "op `const` takes no field `args`"],
    );

    let (message, _) = broken(|v| instruction(v, 0, 1)["bits"] = json!("0000000000000000"));
    assert_names(
        &message,
        &["instruction 1", "op `sin` takes no field `bits`"],
    );

    let (message, _) = broken(|v| {
        instruction(v, 0, 5)
            .as_object_mut()
            .map(|o| o.remove("value"));
    });
    assert_names(&message, &["instruction 5", "needs field `value`"]);
}

#[test]
fn wrong_arity() {
    let (message, error) = broken(|v| instruction(v, 0, 1)["args"] = json!([0, 0]));
    assert!(matches!(
        error,
        EmitError::Arity {
            instruction: 1,
            expected: 1,
            found: 2,
            ..
        }
    ));
    assert_eq!(
        message,
        "example.json: function `readme`, instruction 1: op `sin` takes 1 operand(s), got 2"
    );
    let (message, _) = broken(|v| {
        instruction(v, 0, 3)
            .as_object_mut()
            .map(|o| o.remove("args"));
    });
    assert_names(
        &message,
        &["instruction 3", "op `mul` takes 2 operand(s), got 0"],
    );
}

#[test]
fn undefined_operand() {
    let (message, error) = broken(|v| instruction(v, 0, 3)["args"] = json!([1, 20]));
    assert!(matches!(
        error,
        EmitError::UndefinedOperand {
            instruction: 3,
            operand: 20,
            ..
        }
    ));
    assert_eq!(
        message,
        "example.json: function `readme`, instruction 3: operand 20 is not defined before use"
    );
    // Not even itself.
    let (message, _) = broken(|v| instruction(v, 0, 3)["args"] = json!([3, 1]));
    assert_names(&message, &["instruction 3", "operand 3 is not defined"]);
}

#[test]
fn input_out_of_range() {
    let (message, error) = broken(|v| instruction(v, 1, 36)["input"] = json!(3));
    assert!(matches!(
        error,
        EmitError::InputOutOfRange {
            instruction: 36,
            ..
        }
    ));
    assert_eq!(
        message,
        "example.json: function `all_ops`, instruction 36: input 3 is out of range (the function has 3 input(s))"
    );
}

#[test]
fn input_index_out_of_range() {
    let (message, error) = broken(|v| instruction(v, 0, 2)["index"] = json!(2));
    assert!(matches!(
        error,
        EmitError::InputIndexOutOfRange {
            index: 2,
            len: 2,
            ..
        }
    ));
    assert_eq!(
        message,
        "example.json: function `readme`, instruction 2: index 2 of input `x` is out of range (it has 2 entries)"
    );
}

#[test]
fn malformed_bits() {
    for bits in [
        "4008",
        "4008000000000000a",
        "4008G00000000000",
        "4008000000000000 ",
        "400800000000000A",
    ] {
        let (message, error) = broken(|v| instruction(v, 0, 5)["bits"] = json!(bits));
        assert!(
            matches!(error, EmitError::MalformedBits { instruction: 5, .. }),
            "{bits}"
        );
        assert_eq!(
            message,
            format!(
                "example.json: function `readme`, instruction 5: const bits `{bits}` are not 16 lower-case hex digits"
            )
        );
    }
}

#[test]
fn const_bits_and_value_must_agree() {
    let (message, error) = broken(|v| instruction(v, 0, 5)["value"] = json!(3.5));
    assert!(matches!(
        error,
        EmitError::ConstMismatch { instruction: 5, .. }
    ));
    assert_eq!(
        message,
        "example.json: function `readme`, instruction 5: const value 3.5 does not match bits 4008000000000000 (the bits are 3.0)"
    );
    // A finite constant needs its number.
    let (message, _) = broken(|v| instruction(v, 0, 5)["value"] = json!(null));
    assert_names(
        &message,
        &["instruction 5", "const value null", "the bits are 3.0"],
    );
    // A NaN needs null.
    let (message, _) = broken(|v| instruction(v, 0, 5)["bits"] = json!("7ff8000000000000"));
    assert_names(
        &message,
        &[
            "instruction 5",
            "the bits are NaN, so the value must be null",
        ],
    );
    // The sign of zero counts.
    let (message, _) = broken(|v| instruction(v, 1, 3)["value"] = json!(0.0));
    assert_names(
        &message,
        &[
            "function `all_ops`",
            "instruction 3",
            "const value 0.0 does not match bits 8000000000000000",
        ],
    );
}

#[test]
fn output_value_must_be_defined() {
    let (message, error) =
        broken(|v| function(v, 0)["outputs"][0]["nonzeros"][1]["value"] = json!(6));
    assert!(matches!(
        error,
        EmitError::UndefinedOutputValue {
            nonzero: 1,
            value: 6,
            ..
        }
    ));
    assert_eq!(
        message,
        "example.json: function `readme`, output `y`, nonzero 1: value 6 is not defined (the function has 6 instruction(s))"
    );
}

#[test]
fn nonzero_outside_the_shape() {
    let (message, error) =
        broken(|v| function(v, 0)["outputs"][0]["nonzeros"][2]["row"] = json!(3));
    assert!(matches!(
        error,
        EmitError::NonzeroOutOfShape {
            nonzero: 2,
            row: 3,
            ..
        }
    ));
    assert_eq!(
        message,
        "example.json: function `readme`, output `y`, nonzero 2: (3, 0) is outside the 3x1 shape"
    );
    let (message, _) = broken(|v| function(v, 1)["outputs"][0]["nonzeros"][35]["col"] = json!(10));
    assert_names(
        &message,
        &[
            "function `all_ops`",
            "output `M`",
            "nonzero 35",
            "(3, 10) is outside the 4x10 shape",
        ],
    );
}

#[test]
fn nonzeros_must_be_sorted_column_major() {
    let (message, error) = broken(|v| {
        let nonzeros = &mut function(v, 0)["outputs"][0]["nonzeros"];
        nonzeros[0]["row"] = json!(1);
        nonzeros[1]["row"] = json!(0);
    });
    assert!(
        matches!(error, EmitError::NonzeroNotSorted { nonzero: 1, .. }),
        "{error:?}"
    );
    assert_eq!(
        message,
        "example.json: function `readme`, output `y`, nonzero 1: (0, 0) follows (1, 0); non-zeros must be sorted column-major, by (col, row)"
    );
    // Row-major order is the classic mistake.
    let (message, _) = broken(|v| {
        let nonzeros = &mut function(v, 1)["outputs"][0]["nonzeros"];
        nonzeros[1]["row"] = json!(0);
        nonzeros[1]["col"] = json!(1);
        nonzeros[4]["row"] = json!(1);
        nonzeros[4]["col"] = json!(0);
    });
    assert_names(
        &message,
        &["output `M`", "nonzero 2", "(2, 0) follows (0, 1)"],
    );
}

#[test]
fn nonzeros_must_not_repeat() {
    let (message, error) =
        broken(|v| function(v, 0)["outputs"][0]["nonzeros"][1]["row"] = json!(0));
    assert!(matches!(
        error,
        EmitError::NonzeroDuplicate {
            nonzero: 1,
            row: 0,
            col: 0,
            ..
        }
    ));
    assert_eq!(
        message,
        "example.json: function `readme`, output `y`, nonzero 1: (0, 0) is listed twice"
    );
}

#[test]
fn names_and_labels_must_be_identifiers() {
    let cases: &[(&str, Edit, &[&str])] = &[
        (
            "model",
            |v| v["model"] = json!("my model"),
            &["model name", "`my model`"],
        ),
        (
            "function",
            |v| function(v, 0)["name"] = json!("fn"),
            &["function 0, name", "`fn`", "keyword"],
        ),
        (
            "2024 keyword",
            |v| function(v, 0)["name"] = json!("gen"),
            &["`gen`", "keyword"],
        ),
        (
            "input",
            |v| function(v, 0)["inputs"][0]["name"] = json!("x-y"),
            &["function `readme`, input 0, name", "`x-y`"],
        ),
        (
            "output",
            |v| function(v, 0)["outputs"][0]["name"] = json!("1y"),
            &["function `readme`, output 0, name", "`1y`", "must start"],
        ),
        (
            "label",
            |v| function(v, 1)["inputs"][2]["labels"][0] = json!("type"),
            &[
                "function `all_ops`, input `w`, label 0",
                "`type`",
                "keyword",
            ],
        ),
        (
            "empty label",
            |v| function(v, 0)["inputs"][0]["labels"][1] = json!(""),
            &["input `x`, label 1", "empty"],
        ),
        (
            "non-ascii",
            |v| function(v, 0)["inputs"][0]["labels"][0] = json!("α"),
            &["label 0", "`α`"],
        ),
        (
            "underscore",
            |v| function(v, 0)["inputs"][0]["name"] = json!("_"),
            &["`_`"],
        ),
    ];
    for (what, edit, parts) in cases {
        let (message, error) = broken(edit);
        assert!(
            matches!(error, EmitError::InvalidIdentifier { .. }),
            "{what}: {error:?}"
        );
        assert_names(&message, parts);
    }
}

#[test]
fn names_and_labels_must_be_unique() {
    let cases: &[(&str, Edit, &str)] = &[
        (
            "function",
            |v| function(v, 1)["name"] = json!("readme"),
            "example.json: function 1: duplicate function name `readme`",
        ),
        (
            "input",
            |v| function(v, 1)["inputs"][2]["name"] = json!("x"),
            "example.json: function `all_ops`, input 2: duplicate input name `x`",
        ),
        (
            "output",
            |v| function(v, 1)["outputs"][1]["name"] = json!("M"),
            "example.json: function `all_ops`, output 1: duplicate output name `M`",
        ),
        (
            "label across inputs",
            |v| function(v, 1)["inputs"][2]["labels"][0] = json!("p"),
            "example.json: function `all_ops`, input `w`, label 0: duplicate label (labels are unique across all inputs of a function) `p`",
        ),
    ];
    for (what, edit, expected) in cases {
        let (message, error) = broken(edit);
        assert!(
            matches!(error, EmitError::DuplicateName { .. }),
            "{what}: {error:?}"
        );
        assert_eq!(&message, expected, "{what}");
    }
}

#[test]
fn empty_inputs_and_outputs() {
    let (message, error) = broken(|v| function(v, 0)["outputs"] = json!([]));
    assert!(matches!(error, EmitError::Empty { .. }));
    assert_eq!(
        message,
        "example.json: function `readme`: the function has no outputs (at least one is needed)"
    );
    let (message, error) = broken(|v| {
        let input = &mut function(v, 1)["inputs"][1];
        input["labels"] = json!([]);
        input["units"] = json!([]);
    });
    assert!(matches!(error, EmitError::Empty { .. }));
    assert_eq!(
        message,
        "example.json: function `all_ops`, input `unused`: the input has no labels, so no entries (at least one is needed)"
    );
}

#[test]
fn shapes_must_agree() {
    let (message, error) = broken(|v| function(v, 0)["inputs"][0]["units"] = json!(["rad"]));
    assert!(matches!(error, EmitError::Shape { .. }));
    assert_eq!(
        message,
        "example.json: function `readme`, input `x`: 2 labels but 1 units (one unit per label)"
    );
    let (message, _) = broken(|v| function(v, 1)["outputs"][0]["col_labels"] = json!(["c0"]));
    assert_names(
        &message,
        &["output `M`", "col_labels has 1 entries, the shape needs 10"],
    );
    let (message, _) = broken(|v| function(v, 0)["outputs"][0]["cols"] = json!(0));
    assert_names(&message, &["output `y`", "shape 3x0"]);
    let (message, _) = broken(|v| function(v, 0)["outputs"][0]["rows"] = json!(u64::MAX));
    assert_names(&message, &["output `y`", "too large"]);
}

#[test]
fn op_counts_must_match_the_instructions() {
    let cases: &[(Edit, &str)] = &[
        (
            |v| function(v, 0)["op_counts"]["by_op"]["sin"] = json!(2),
            "by_op says 2 `sin`, the instructions have 1",
        ),
        (
            |v| {
                function(v, 0)["op_counts"]["by_op"]
                    .as_object_mut()
                    .map(|o| o.remove("twice"));
            },
            "by_op does not list `twice`, the instructions have 1",
        ),
        (
            |v| function(v, 0)["op_counts"]["by_op"]["input"] = json!(2),
            "by_op counts `input`, which op_counts excludes",
        ),
        (
            |v| function(v, 0)["op_counts"]["by_op"]["erf"] = json!(1),
            "by_op names unknown op `erf`",
        ),
        (
            |v| function(v, 0)["op_counts"]["total"] = json!(4),
            "total is 4, by_op sums to 3",
        ),
    ];
    for (edit, detail) in cases {
        let (message, error) = broken(edit);
        assert!(matches!(error, EmitError::OpCounts { .. }), "{error:?}");
        assert_eq!(
            message,
            format!("example.json: function `readme`: op_counts: {detail}")
        );
    }
}

#[test]
fn input_named_like_a_local_is_rejected_at_emission() {
    let mut ir = common::example_ir();
    ir.functions[0].inputs[0].name = "t3".to_owned();
    // A valid IR by the README...
    dronegen_emit::validate(&ir).unwrap();
    // ...that the emitter cannot write without shadowing.
    let message = dronegen_emit::emit(&ir).unwrap_err().to_string();
    assert_eq!(
        message,
        "example.json: function `readme`, input 0, name: `t3` is not usable as a Rust identifier: it clashes with the emitter's local names `t0`, `t1`, ..."
    );
}

#[test]
fn unknown_function() {
    let ir = common::example_ir();
    for error in [
        dronegen_emit::emit_function(&ir, "nope").unwrap_err(),
        dronegen_emit::listing(&ir, "nope").unwrap_err(),
    ] {
        assert!(matches!(error, EmitError::UnknownFunction { .. }));
        assert_eq!(
            error.to_string(),
            "example.json: no function `nope` (the file has: readme, all_ops)"
        );
    }
}

#[test]
fn bad_math_path() {
    let ir = common::example_ir();
    let options = EmitOptions {
        math_path: "crate::math::".to_owned(),
        ..EmitOptions::default()
    };
    let error = dronegen_emit::emit_with(&ir, &options).unwrap_err();
    assert!(matches!(error, EmitError::MathPath { .. }), "{error:?}");
    assert!(
        error
            .to_string()
            .starts_with("math path `crate::math::` is not a Rust path")
    );
}

#[test]
fn emission_validates_an_ir_built_in_memory() {
    let mut ir = common::example_ir();
    ir.functions[1].instructions[5] = dronegen_emit::ir::Instruction::Apply {
        op: dronegen_emit::ir::Op::Add,
        args: vec![0, 99],
    };
    let message = dronegen_emit::emit(&ir).unwrap_err().to_string();
    assert_eq!(
        message,
        "example.json: function `all_ops`, instruction 5: operand 99 is not defined before use"
    );
    ir.file.clear();
    let message = dronegen_emit::listing(&ir, "all_ops")
        .unwrap_err()
        .to_string();
    assert!(
        message.starts_with("<ir>: function `all_ops`, instruction 5"),
        "{message}"
    );
}

#[test]
fn evaluate_rejects_inputs_that_do_not_fit() {
    let ir = common::example_ir();
    let readme = ir.function("readme").unwrap();
    let error = dronegen_emit::evaluate(readme, &[]).unwrap_err();
    assert!(matches!(error, EmitError::Evaluate { .. }));
    assert_eq!(
        error.to_string(),
        "function `readme`: expected 1 input(s), got 0"
    );
    let error = dronegen_emit::evaluate(readme, &[&[1.0]]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "function `readme`: input `x` has 2 entries, got 1"
    );
}
