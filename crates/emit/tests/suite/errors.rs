//! Every error class, each triggered by a malformed copy of the fixture; the
//! messages name the file, the function and the instruction (or output,
//! input, non-zero) at fault.

use crate::common;

use common::{FILE, broken, function, instruction};
use dronegen_emit::{EmitOptions, ErrorKind};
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
    assert!(error.kind() == ErrorKind::Json, "{error:?}");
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
    assert!(error.kind() == ErrorKind::Json, "{error:?}");
    assert_names(&message, &["unknown field `extra`", "line "]);
}

#[test]
fn unknown_instruction_field_is_rejected() {
    let (message, error) = broken(|v| instruction(v, 0, 1)["comment"] = json!("hi"));
    assert!(error.kind() == ErrorKind::Json, "{error:?}");
    assert_names(&message, &["unknown field `comment`"]);
}

#[test]
fn unsupported_format() {
    let (message, error) = broken(|v| v["format"] = json!("casadi"));
    assert!(error.kind() == ErrorKind::UnsupportedFormat, "{error:?}");
    assert_eq!(
        message,
        "example.json: unsupported format \"casadi\" (expected \"dronegen-ir\")"
    );
    let (_, error) = broken(|v| {
        v.as_object_mut().map(|o| o.remove("format"));
    });
    assert_eq!(error.kind(), ErrorKind::UnsupportedFormat);
    assert!(error.message().contains("missing"), "{error:?}");
}

#[test]
fn unsupported_version_is_reported_before_the_shape() {
    // A version-4 file may have other fields: the version is what is wrong.
    let (message, error) = broken(|v| {
        v["version"] = json!(4);
        v["new_field"] = json!(true);
    });
    assert!(error.kind() == ErrorKind::UnsupportedVersion, "{error:?}");
    assert_eq!(
        message,
        "example.json: unsupported IR version 4 (this emitter reads version 3)"
    );
}

#[test]
fn unknown_op_is_rejected_by_name() {
    let (message, error) = broken(|v| instruction(v, 1, 17)["op"] = json!("erf"));
    assert!(error.kind() == ErrorKind::UnknownOp, "{error:?}");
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
    assert!(error.kind() == ErrorKind::MalformedInstruction);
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
    assert!(error.kind() == ErrorKind::Arity);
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
    assert!(error.kind() == ErrorKind::Undefined);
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
    assert!(error.kind() == ErrorKind::Undefined);
    assert_eq!(
        message,
        "example.json: function `all_ops`, instruction 36: input 3 is out of range (the function has 3 input(s))"
    );
}

#[test]
fn input_index_out_of_range() {
    let (message, error) = broken(|v| instruction(v, 0, 2)["index"] = json!(2));
    assert!(error.kind() == ErrorKind::Undefined);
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
        assert!(error.kind() == ErrorKind::Constant, "{bits}");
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
    assert!(error.kind() == ErrorKind::Constant);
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
    assert!(error.kind() == ErrorKind::Undefined);
    assert_eq!(
        message,
        "example.json: function `readme`, output `y`, nonzero 1: value 6 is not defined (the function has 6 instruction(s))"
    );
}

#[test]
fn nonzero_outside_the_shape() {
    let (message, error) =
        broken(|v| function(v, 0)["outputs"][0]["nonzeros"][2]["row"] = json!(3));
    assert!(error.kind() == ErrorKind::Nonzero);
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
    assert!(error.kind() == ErrorKind::Nonzero, "{error:?}");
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
    assert!(error.kind() == ErrorKind::Nonzero);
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
            "vector",
            |v| v["vectors"][0]["name"] = json!("Argument"),
            &["vector 0, name", "`Argument`", "snake case"],
        ),
        (
            "row label",
            |v| function(v, 1)["outputs"][1]["row_labels"][1] = json!("2nd"),
            &["function `all_ops`", "output `v`, row_labels 1", "`2nd`"],
        ),
        (
            "column label of a table",
            |v| v["constants"][0]["col_labels"][1] = json!("y y"),
            &["constant 0 (`corner`)", "column label 1", "`y y`"],
        ),
        (
            "parameter field",
            |v| v["vectors"][2]["labels"][0] = json!("Type"),
            &["vector `inertia`, label 0", "`type`", "keyword"],
        ),
        (
            "output",
            |v| function(v, 0)["outputs"][0]["name"] = json!("1y"),
            &["function `readme`, output 0, name", "`1y`", "must start"],
        ),
        (
            "label",
            |v| v["vectors"][3]["labels"][0] = json!("type"),
            &["vector `third`, label 0", "`type`", "keyword"],
        ),
        (
            "empty label",
            |v| v["vectors"][0]["labels"][1] = json!(""),
            &["vector `argument`, label 1", "empty"],
        ),
        (
            "non-ascii",
            |v| v["vectors"][0]["labels"][0] = json!("α"),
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
            error.kind() == ErrorKind::InvalidIdentifier,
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
            |v| v["vectors"][3]["labels"][0] = json!("p"),
            "example.json: function `all_ops`, input `w` (vector `third`): duplicate label (labels are unique across all inputs of a function) `p`",
        ),
        (
            "label within a vector",
            |v| v["vectors"][0]["labels"][1] = json!("a"),
            "example.json: vector `argument`, label 1: duplicate label `a`",
        ),
        (
            "index constant",
            |v| v["vectors"][0]["labels"][1] = json!("A"),
            "example.json: vector `argument`, label 1: label `A` gives the index constant `A`, which another label or a generated item already takes",
        ),
        (
            "vector",
            |v| v["vectors"][1]["name"] = json!("argument"),
            "example.json: vector 1: duplicate vector name `argument`",
        ),
        (
            "table",
            |v| v["constants"][1]["name"] = json!("corner"),
            "example.json: constant 1 (`corner`): `CORNER` is already an item of vector `positive`'s module",
        ),
    ];
    for (what, edit, expected) in cases {
        let (message, error) = broken(edit);
        assert!(
            error.kind() == ErrorKind::DuplicateName,
            "{what}: {error:?}"
        );
        assert_eq!(&message, expected, "{what}");
    }
}

#[test]
fn empty_inputs_and_outputs() {
    let (message, error) = broken(|v| function(v, 0)["outputs"] = json!([]));
    assert!(error.kind() == ErrorKind::Shape);
    assert_eq!(
        message,
        "example.json: function `readme`: the function has no outputs (at least one is needed)"
    );
    let (message, error) = broken(|v| {
        let vector = &mut v["vectors"][2];
        vector["labels"] = json!([]);
        vector["units"] = json!([]);
        vector["entry_docs"] = json!([]);
        vector["defaults"] = json!([]);
        vector["constraints"] = json!([]);
        vector["samples"] = json!([]);
    });
    assert!(error.kind() == ErrorKind::Shape);
    assert_eq!(
        message,
        "example.json: vector `inertia`: the vector has no labels, so no entries (at least one is needed)"
    );
}

#[test]
fn shapes_must_agree() {
    let (message, error) = broken(|v| v["vectors"][0]["units"] = json!(["rad"]));
    assert!(error.kind() == ErrorKind::Shape);
    assert_eq!(
        message,
        "example.json: vector `argument`: 2 labels but 1 units (one per label)"
    );
    let (message, _) = broken(|v| v["vectors"][0]["entry_docs"] = json!([]));
    assert_names(
        &message,
        &["vector `argument`", "2 labels but 0 entry_docs"],
    );
    let (message, _) = broken(|v| v["vectors"][2]["defaults"] = json!([1.0, 2.0]));
    assert_names(&message, &["vector `inertia`", "1 labels but 2 defaults"]);
    let (message, _) = broken(|v| v["constants"][0]["values"] = json!([[1.0, 2.0]]));
    assert_names(
        &message,
        &[
            "constant 0 (`corner`)",
            "1 rows, vector `positive` has 2 entries",
        ],
    );
    let (message, _) = broken(|v| v["constants"][0]["values"][1] = json!([1.0]));
    assert_names(&message, &["row 1", "1 values, the table has 2 columns"]);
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
        assert!(error.kind() == ErrorKind::OpCounts, "{error:?}");
        assert_eq!(
            message,
            format!("example.json: function `readme`, op_counts: {detail}")
        );
    }
}

#[test]
fn input_named_like_a_local_is_rejected_by_parse() {
    // The emitted functions name their values `t_` and digits...
    let (message, error) = broken(|v| function(v, 0)["inputs"][0]["name"] = json!("t_12_2b"));
    assert_eq!(error.kind(), ErrorKind::InvalidIdentifier);
    assert_eq!(
        message,
        "example.json: function `readme`, input 0, name: `t_12_2b` clashes with the emitter's local names (`t_` or `c_` and digits, `INPUT_LABEL`), `prepared`, `lane`, `out`, `N`"
    );
    // ...the prepared values of the per-call functions `prepared`...
    let (message, _) = broken(|v| function(v, 1)["inputs"][2]["name"] = json!("prepared"));
    assert!(message.contains("`prepared` clashes"), "{message}");
    // ...the lanes' loop variable, output and length `lane`, `out`, `N`...
    let (message, _) = broken(|v| function(v, 1)["inputs"][2]["name"] = json!("lane"));
    assert!(message.contains("`lane` clashes"), "{message}");
    // ...and the local an input entry is read into `INPUT_LABEL`.
    let (message, _) = broken(|v| function(v, 1)["inputs"][2]["name"] = json!("x_q"));
    assert!(message.contains("`x_q` clashes"), "{message}");
}

#[test]
fn output_named_like_an_argument_of_into_is_rejected_by_parse() {
    // `all_ops` has structural zeros, so an `all_ops_into` whose arguments
    // are its inputs and its outputs.
    let (message, error) = broken(|v| function(v, 1)["outputs"][1]["name"] = json!("x"));
    assert_eq!(error.kind(), ErrorKind::InvalidIdentifier);
    assert_eq!(
        message,
        "example.json: function `all_ops`, output 1, name: output `x` clashes with an input name or the emitter's local names (`t_` or `c_` and digits, `prepared`), as an argument of `all_ops_into`"
    );
    let (message, _) = broken(|v| function(v, 1)["outputs"][0]["name"] = json!("prepared"));
    assert!(message.contains("output `prepared` clashes"), "{message}");
    // `readme`'s output is dense: no `_into` form, no clash, and it emits.
    let mut value = common::example_value();
    function(&mut value, 0)["outputs"][0]["name"] = json!("x");
    let ir = dronegen_emit::parse(&serde_json::to_string(&value).unwrap(), FILE).unwrap();
    dronegen_emit::emit(&ir).unwrap();
}

#[test]
fn vectors_are_declared_and_typed() {
    let (message, error) = broken(|v| function(v, 0)["inputs"][0]["vector"] = json!("nope"));
    assert_eq!(error.kind(), ErrorKind::Vector);
    assert_eq!(
        message,
        "example.json: function `readme`, input 0: no vector `nope` (the file declares: `argument`, `positive`, `inertia`, `third`)"
    );
    let (message, error) = broken(|v| {
        v["vectors"][2]
            .as_object_mut()
            .map(|o| o.remove("defaults"));
    });
    assert_eq!(error.kind(), ErrorKind::Vector);
    assert_names(&message, &["vector `inertia`", "needs `defaults`"]);
    let (message, _) = broken(|v| v["vectors"][0]["defaults"] = json!([1.0, 2.0]));
    assert_names(
        &message,
        &["vector `argument`", "per_call vector has no `defaults`"],
    );
    let (message, error) = broken(|v| v["vectors"][0]["kind"] = json!("sometimes"));
    assert_eq!(error.kind(), ErrorKind::Json);
    assert_names(&message, &["unknown variant `sometimes`"]);
    let (message, _) = broken(|v| v["constants"][0]["vector"] = json!("missing"));
    assert_names(&message, &["constant 0 (`corner`)", "no vector `missing`"]);
}

#[test]
fn every_entry_declares_a_constraint_and_a_sampling_range() {
    let (message, error) = broken(|v| {
        v["vectors"][2]
            .as_object_mut()
            .map(|o| o.remove("constraints"));
    });
    assert_eq!(error.kind(), ErrorKind::Json);
    assert_names(&message, &["missing field `constraints`"]);
    let (message, error) = broken(|v| v["vectors"][0]["samples"] = json!([]));
    assert_eq!(error.kind(), ErrorKind::Shape);
    assert_names(
        &message,
        &[
            "vector `argument`",
            "2 labels but 0 samples (one per label)",
        ],
    );
    let (message, error) = broken(|v| v["vectors"][0]["constraints"][1] = json!("small"));
    assert_eq!(error.kind(), ErrorKind::Json);
    assert_names(&message, &["unknown variant `small`"]);
}

#[test]
fn constraints_and_samples_must_agree() {
    let cases: [(Edit, &[&str]); 6] = [
        (
            |v| v["vectors"][2]["defaults"] = json!([5.0]),
            &[
                "vector `inertia`, entry `z`",
                "default 5 breaks the constraint `range` [1, 4]",
            ],
        ),
        (
            |v| v["vectors"][2]["constraints"] = json!([{"range": [4.0, 1.0]}]),
            &[
                "entry `z`",
                "constraint range [4, 1] is not a finite interval",
            ],
        ),
        (
            |v| v["vectors"][1]["samples"][0] = json!({"uniform": [-1.0, 2.0]}),
            &[
                "vector `positive`, entry `p`",
                "sampling range [-1, 2] leaves the constraint `positive`",
            ],
        ),
        (
            |v| v["vectors"][3]["samples"][0] = json!({"uniform": [-0.5, 3.0]}),
            &["entry `r`", "leaves the constraint `non_negative`"],
        ),
        (
            |v| v["vectors"][0]["samples"][0] = json!({"log_uniform": [0.0, 1.0]}),
            &[
                "entry `a`",
                "log_uniform sampling range [0, 1] must start above 0",
            ],
        ),
        (
            |v| v["vectors"][0]["samples"][1] = json!({"uniform": [1.0, 1.0]}),
            &[
                "entry `b`",
                "sampling range [1, 1] is not a finite interval",
            ],
        ),
    ];
    for (edit, parts) in cases {
        let (message, error) = broken(edit);
        assert_eq!(error.kind(), ErrorKind::Vector, "{message}");
        assert_names(&message, parts);
    }
}

#[test]
fn constpow_exponent_must_be_a_constant() {
    let ir = common::example_ir();
    let all_ops = ir.function("all_ops").unwrap();
    let constpow = all_ops
        .instructions()
        .iter()
        .position(|i| i.op_name() == "constpow")
        .expect("the fixture has a constpow");
    let base = all_ops.instructions()[constpow].args()[0];
    let (message, error) = broken(|v| instruction(v, 1, constpow)["args"] = json!([base, base]));
    assert_eq!(error.kind(), ErrorKind::Constant);
    assert_eq!(
        message,
        format!(
            "example.json: function `all_ops`, instruction {constpow}: the exponent of `constpow` must be a `const`"
        )
    );
}

#[test]
fn unknown_function() {
    let ir = common::example_ir();
    for error in [
        dronegen_emit::emit_function(&ir, "nope").unwrap_err(),
        dronegen_emit::listing(&ir, "nope").unwrap_err(),
    ] {
        assert!(error.kind() == ErrorKind::UnknownFunction);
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
    assert!(error.kind() == ErrorKind::Options, "{error:?}");
    assert!(
        error
            .to_string()
            .starts_with("example.json: math path `crate::math::` is not a Rust path"),
        "{error}"
    );
}

#[test]
fn evaluate_rejects_inputs_that_do_not_fit() {
    let ir = common::example_ir();
    let readme = ir.function("readme").unwrap();
    let error = dronegen_emit::evaluate(readme, &[]).unwrap_err();
    assert!(error.kind() == ErrorKind::Evaluate);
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
