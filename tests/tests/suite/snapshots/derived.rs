//! The forms of a function that its snapshot prints once. The per-call
//! function (`F_prepared`, or `F` with nothing prepared) is printed whole;
//! `F_lanes` and `F_into` (`F_prepared_into`) hold its statements, which
//! [`fold`] checks and replaces by one line saying so, so that a model edit
//! moves each statement once in the review, not three times:
//!
//! - `F_lanes`: per lane, the per-call function's value statements (each
//!   value of the sines and cosines over the lanes read in lane `lane`) in
//!   the lane-wise order, then its result written into lane `lane` of `out`
//!   (`out.set_lane(lane, [..])`);
//! - `F_into`: the per-call function's statements in its order, each store
//!   into the output's argument instead of the zeroed result.
//!
//! What runs before the lane loop and the reads of each lane stay printed.

use quote::ToTokens;
use syn::{Expr, ItemFn, Pat, Stmt};

/// `rust` (the items of function `function`, as `emit_function` prints
/// them) with the bodies of `F_lanes` and `F_into` folded; panics where
/// one is not the per-call function's statements.
pub fn fold(rust: &str, function: &str) -> String {
    let file = syn::parse_file(rust).unwrap_or_else(|e| panic!("{function}: {e}"));
    let find = |name: &str| {
        file.items.iter().find_map(|item| match item {
            syn::Item::Fn(f) if f.sig.ident == name => Some(f),
            _ => None,
        })
    };
    let prepared = format!("{function}_prepared");
    let (per_call_name, per_call) = match find(&prepared) {
        Some(f) => (prepared.clone(), f),
        None => (
            function.to_owned(),
            find(function).unwrap_or_else(|| panic!("{function}: no such item")),
        ),
    };
    let mut folded = rust.to_owned();
    let lanes_name = format!("{function}_lanes");
    if let Some(lanes) = find(&lanes_name) {
        check_lanes(&lanes_name, per_call, lanes);
        folded = fold_lanes(&folded, &lanes_name, &per_call_name);
    }
    let into_name = format!("{per_call_name}_into");
    if let Some(into) = find(&into_name) {
        let outputs = check_into(&into_name, per_call, into);
        folded = fold_into(&folded, &into_name, &per_call_name, &outputs);
    }
    folded
}

fn tokens(item: &impl ToTokens) -> String {
    item.to_token_stream().to_string()
}

/// Whether `statement` computes values: `let t: f64 = ...;` or
/// `let (s, c): (f64, f64) = ...;` (not a read of an input, the sines and
/// cosines over several angles, or the zeroed result).
fn is_value(statement: &Stmt) -> bool {
    let Stmt::Local(local) = statement else {
        return false;
    };
    let Pat::Type(typed) = &local.pat else {
        return false;
    };
    match &*typed.pat {
        Pat::Ident(ident) => ident.mutability.is_none(),
        Pat::Tuple(tuple) => tuple.elems.iter().all(|e| matches!(e, Pat::Ident(_))),
        _ => false,
    }
}

/// A lane-wise expression as the per-call function writes it: without the
/// index `[lane]` of the values over the lanes.
fn scalar(text: &str) -> String {
    text.replace(" [lane]", "")
}

/// The elements of an array expression.
fn elements(expr: &Expr) -> Vec<String> {
    match expr {
        Expr::Array(array) => array.elems.iter().map(|e| scalar(&tokens(e))).collect(),
        other => panic!("not an array: {}", tokens(other)),
    }
}

/// The per-call function's result, per output, per flat entry (`0.0` where
/// it stores nothing).
fn per_call_result(name: &str, per_call: &ItemFn, lens: &[usize]) -> Vec<Vec<String>> {
    let statements = &per_call.block.stmts;
    match statements.last() {
        Some(Stmt::Expr(Expr::Array(array), None)) => vec![elements(&Expr::Array(array.clone()))],
        Some(Stmt::Expr(Expr::Tuple(tuple), None))
            if tuple.elems.iter().all(|e| matches!(e, Expr::Array(_))) =>
        {
            tuple.elems.iter().map(elements).collect()
        }
        Some(Stmt::Expr(Expr::Path(_), None)) => {
            let mut result: Vec<Vec<String>> = lens
                .iter()
                .map(|&len| vec!["0.0".to_owned(); len])
                .collect();
            for statement in statements {
                let Stmt::Expr(Expr::Assign(assign), _) = statement else {
                    continue;
                };
                let (output, index) = store_target(name, &assign.left, lens.len() == 1);
                result[output][index] = tokens(&*assign.right);
            }
            result
        }
        _ => panic!("{name}: the result is neither arrays nor a stored local"),
    }
}

/// The output and flat index a store `out[k]` or `out.o[k]` writes.
fn store_target(name: &str, target: &Expr, single: bool) -> (usize, usize) {
    let Expr::Index(index) = target else {
        panic!("{name}: a store into {}", tokens(target));
    };
    let flat = tokens(&*index.index)
        .parse()
        .unwrap_or_else(|e| panic!("{name}: index {}: {e}", tokens(&*index.index)));
    let output = match (&*index.expr, single) {
        (Expr::Path(_), true) => 0,
        (Expr::Field(field), false) => tokens(&field.member)
            .parse()
            .unwrap_or_else(|e| panic!("{name}: field {}: {e}", tokens(&field.member))),
        (other, _) => panic!("{name}: a store into {}", tokens(other)),
    };
    (output, flat)
}

/// `F_lanes` against the per-call function: the same value statements,
/// the same result.
fn check_lanes(name: &str, per_call: &ItemFn, lanes: &ItemFn) {
    let body = lanes
        .block
        .stmts
        .iter()
        .find_map(|statement| match statement {
            Stmt::Expr(Expr::ForLoop(for_loop), _) => Some(&for_loop.body.stmts),
            _ => None,
        })
        .unwrap_or_else(|| panic!("{name}: no loop over the lanes"));
    let sorted = |statements: Vec<String>| {
        let mut statements = statements;
        statements.sort();
        statements
    };
    let per_lane = sorted(
        body.iter()
            .filter(|s| is_value(s))
            .map(|s| scalar(&tokens(s)))
            .collect(),
    );
    let per_call_values = sorted(
        per_call
            .block
            .stmts
            .iter()
            .filter(|s| is_value(s))
            .map(tokens)
            .collect(),
    );
    assert!(!per_lane.is_empty(), "{name}: no value statements");
    assert_eq!(
        per_lane, per_call_values,
        "{name}: the lane-wise statements are not the per-call function's"
    );
    let writes: Vec<Vec<String>> = body
        .iter()
        .filter_map(|statement| match statement {
            Stmt::Expr(Expr::MethodCall(call), _) if call.method == "set_lane" => {
                call.args.iter().nth(1).map(elements)
            }
            _ => None,
        })
        .collect();
    let lens: Vec<usize> = writes.iter().map(Vec::len).collect();
    assert_eq!(
        writes,
        per_call_result(name, per_call, &lens),
        "{name}: the lane-wise result is not the per-call function's"
    );
}

/// `F_into` against the per-call function (which stores its result): the
/// same statements in the same order, each store into the output's
/// argument. The names of the output arguments.
fn check_into(name: &str, per_call: &ItemFn, into: &ItemFn) -> Vec<String> {
    let inputs = per_call.sig.inputs.len();
    let outputs: Vec<String> = into
        .sig
        .inputs
        .iter()
        .skip(inputs)
        .map(|argument| match argument {
            syn::FnArg::Typed(typed) => tokens(&*typed.pat),
            syn::FnArg::Receiver(_) => panic!("{name}: a receiver"),
        })
        .collect();
    assert!(!outputs.is_empty(), "{name}: no output arguments");
    let single = outputs.len() == 1;
    let mut expected = Vec::new();
    for statement in &per_call.block.stmts {
        match statement {
            Stmt::Local(local) if tokens(&local.pat).starts_with("mut out") => {}
            Stmt::Expr(Expr::Path(_), None) => {}
            Stmt::Expr(Expr::Assign(assign), _) => {
                let (output, index) = store_target(name, &assign.left, single);
                expected.push(format!(
                    "{} [{index}] = {} ;",
                    outputs[output],
                    tokens(&*assign.right)
                ));
            }
            other => expected.push(tokens(other)),
        }
    }
    let actual: Vec<String> = into.block.stmts.iter().map(tokens).collect();
    assert_eq!(
        actual, expected,
        "{name}: the statements are not the per-call function's"
    );
    outputs
}

/// The lines of function `name` in `rust`: the index of its `pub fn` line
/// and of its closing `}`.
fn lines_of(lines: &[&str], name: &str) -> (usize, usize) {
    let start = lines
        .iter()
        .position(|line| {
            line.strip_prefix("pub fn ")
                .and_then(|rest| rest.strip_prefix(name))
                .is_some_and(|rest| rest.starts_with(['(', '<']))
        })
        .unwrap_or_else(|| panic!("no line `pub fn {name}`"));
    let end = start
        + lines[start..]
            .iter()
            .position(|line| *line == "}")
            .unwrap_or_else(|| panic!("`{name}` does not end"));
    (start, end)
}

/// `rust` with the loop body of `F_lanes` after the lane's reads replaced
/// by a line naming the per-call function.
fn fold_lanes(rust: &str, name: &str, per_call: &str) -> String {
    let lines: Vec<&str> = rust.lines().collect();
    let (start, end) = lines_of(&lines, name);
    let loop_start = start
        + lines[start..end]
            .iter()
            .position(|line| line.starts_with("    for lane in "))
            .unwrap_or_else(|| panic!("{name}: no loop line"));
    let loop_end = end - 1;
    assert_eq!(
        lines[loop_end], "    }",
        "{name}: the loop does not end the body"
    );
    // The reads of the lane: `let [..] = x.lane(lane);`, maybe over several lines.
    let mut reads_end = loop_start + 1;
    while lines[reads_end].starts_with("        let [") {
        while !lines[reads_end].ends_with(".lane(lane);") {
            reads_end += 1;
        }
        reads_end += 1;
    }
    let note = format!(
        "        // the value statements of {per_call}() in the lane-wise order, then its result into lane `lane` of out"
    );
    join(&lines[..reads_end], &note, &lines[loop_end..])
}

/// `rust` with the body of `F_into` replaced by a line naming the per-call
/// function and the output arguments.
fn fold_into(rust: &str, name: &str, per_call: &str, outputs: &[String]) -> String {
    let lines: Vec<&str> = rust.lines().collect();
    let (start, end) = lines_of(&lines, name);
    let body_start = start
        + lines[start..end]
            .iter()
            .position(|line| line.ends_with('{') && !line.starts_with(' '))
            .unwrap_or_else(|| panic!("{name}: no body"))
        + 1;
    let note = format!(
        "    // the statements of {per_call}(), each store into {} instead of its result",
        outputs.join(", ")
    );
    join(&lines[..body_start], &note, &lines[end..])
}

fn join(before: &[&str], note: &str, after: &[&str]) -> String {
    let mut text: Vec<&str> = before.to_vec();
    text.push(note);
    text.extend_from_slice(after);
    let mut joined = text.join("\n");
    joined.push('\n');
    joined
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = "pub fn f_prepared(x: &[f64; 1], prepared: &[f64; 1]) -> [f64; 2] {
    let [x_a] = *x;
    let [c_0_2] = *prepared;
    let t_0: f64 = x_a * c_0_2;
    let t_1: f64 = t_0 + x_a;
    [t_0, t_1]
}
pub fn f_lanes<const N: usize>(
    x: &impl crate::math::Lanes<1, N>,
    prepared: &[f64; 1],
    out: &mut impl crate::math::Lanes<2, N>,
) {
    let [c_0_2] = *prepared;
    for lane in 0..N {
        let [x_a] = x.lane(lane);
        let t_0: f64 = x_a * c_0_2;
        let t_1: f64 = t_0 + x_a;
        out.set_lane(lane, [t_0, t_1]);
    }
}
";

    #[test]
    fn the_lane_wise_body_is_folded() {
        let folded = fold(EXAMPLE, "f");
        assert!(folded.contains(
            "        let [x_a] = x.lane(lane);\n        // the value statements of f_prepared()"
        ));
        assert!(!folded.contains("out.set_lane(lane, [t_0, t_1]);"));
        assert_eq!(folded.lines().count(), EXAMPLE.lines().count() - 2);
    }

    #[test]
    #[should_panic(expected = "the lane-wise statements are not the per-call function's")]
    fn a_lane_wise_statement_of_its_own_is_caught() {
        fold(
            &EXAMPLE.replace("t_0 + x_a;\n        out", "t_0 - x_a;\n        out"),
            "f",
        );
    }

    #[test]
    #[should_panic(expected = "the lane-wise result is not the per-call function's")]
    fn a_lane_wise_result_of_its_own_is_caught() {
        fold(&EXAMPLE.replace("[t_0, t_1]);", "[t_1, t_0]);"), "f");
    }
}
