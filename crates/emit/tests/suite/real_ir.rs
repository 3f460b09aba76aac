//! The committed IR files in `generated/ir/`, when present: they parse,
//! validate and emit; the emitted signatures are those the README's tables
//! fix; and, through the evaluator, each combined function agrees with its
//! parts and each Jacobian output with a finite difference of the function
//! it differentiates. The emitter itself knows none of these names: only
//! this test reads the README's tables.
use crate::common;

use std::path::Path;

use dronegen_emit::Ir;

fn load(model: &str) -> Option<Ir> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../generated/ir")
        .join(format!("{model}.json"));
    let json = std::fs::read_to_string(&path).ok()?;
    Some(dronegen_emit::parse(&json, &format!("generated/ir/{model}.json")).unwrap())
}

fn signatures(ir: &Ir) -> Vec<String> {
    let code = dronegen_emit::emit(ir).unwrap();
    let file = syn::parse_file(&code).unwrap();
    file.items
        .iter()
        .filter_map(|item| match item {
            syn::Item::Fn(function) => {
                let sig = &function.sig;
                let params: Vec<String> = sig
                    .inputs
                    .iter()
                    .map(|arg| quote::quote!(#arg).to_string().replace(' ', ""))
                    .collect();
                let output = &sig.output;
                Some(format!(
                    "{}({}){}",
                    sig.ident,
                    params.join(","),
                    quote::quote!(#output).to_string().replace(' ', "")
                ))
            }
            _ => None,
        })
        .collect()
}

#[test]
fn rigid_body_and_quadrotor_have_the_documented_signatures() {
    for model in ["rigid_body", "quadrotor"] {
        let Some(ir) = load(model) else {
            eprintln!("generated/ir/{model}.json not present; skipped");
            continue;
        };
        // the lengths the IR declares for the inputs `x`, `u`, `params`
        let dynamics = ir.function("dynamics").expect("a dynamics function");
        let [x, u, params] = ["x", "u", "params"].map(|name| {
            dynamics
                .inputs()
                .iter()
                .find(|input| input.name() == name)
                .unwrap_or_else(|| panic!("{model}::dynamics has no input `{name}`"))
        });
        let labels = x.labels().join(" ");
        let (x, u, params) = (x.len(), u.len(), params.len());
        let (a, b) = (x * x, x * u);
        let args = format!("x:&[f64;{x}],u:&[f64;{u}],params:&[f64;{params}]");
        let all = signatures(&ir);
        // Each function's parameter-only work has its prepare step and per-call part.
        for function in ["dynamics", "jacobians", "dynamics_and_jacobians"] {
            let upper = function.to_ascii_uppercase();
            assert!(
                all.contains(&format!(
                    "prepare_{function}(params:&[f64;{params}])->[f64;{upper}_PREPARED_LEN]"
                )),
                "{all:?}"
            );
            assert!(all.iter().any(|s| s.starts_with(&format!("{function}_prepared(x:&[f64;{x}],u:&[f64;{u}],prepared:&[f64;{upper}_PREPARED_LEN])->"))), "{all:?}");
            // ... and its lane-wise variant, N calls at once, writing into `out`.
            assert!(all.iter().any(|s| s.starts_with(&format!("{function}_lanes(x:&implcrate::math::Lanes<{x},N>,u:&implcrate::math::Lanes<{u},N>,prepared:&[f64;{upper}_PREPARED_LEN],out:"))), "{all:?}");
        }
        assert!(all.contains(&format!(
            "dynamics_lanes(x:&implcrate::math::Lanes<{x},N>,u:&implcrate::math::Lanes<{u},N>,prepared:&[f64;DYNAMICS_PREPARED_LEN],out:&mutimplcrate::math::Lanes<{x},N>)"
        )));
        // The Jacobians have structural zeros: `_into` variants write only
        // the non-zeros into caller-owned arrays; `dynamics` is dense.
        for function in ["jacobians", "dynamics_and_jacobians"] {
            let upper = function.to_ascii_uppercase();
            let xdot = if function == "jacobians" {
                ""
            } else {
                &format!("xdot:&mut[f64;{x}],")
            };
            let outputs = format!("{xdot}A:&mut[f64;{a}],B:&mut[f64;{b}]");
            for signature in [
                format!(
                    "{function}_prepared_into(x:&[f64;{x}],u:&[f64;{u}],prepared:&[f64;{upper}_PREPARED_LEN],{outputs})"
                ),
                format!("{function}_into({args},{outputs})"),
            ] {
                assert!(all.contains(&signature), "{signature} not in {all:?}");
            }
        }
        assert!(
            !all.iter().any(|s| s.starts_with("dynamics_into")),
            "{all:?}"
        );
        let stateless: Vec<String> = all
            .iter()
            .filter(|s| {
                !s.starts_with("prepare_")
                    && !s.contains("_prepared(")
                    && !s.contains("_lanes(")
                    && !s.contains("_into(")
                    && !s.starts_with("allocation_matrix(")
            })
            .cloned()
            .collect();
        assert_eq!(
            stateless,
            [
                format!("dynamics({args})->[f64;{x}]"),
                format!("jacobians({args})->([f64;{a}],[f64;{b}])"),
                format!("dynamics_and_jacobians({args})->([f64;{x}],[f64;{a}],[f64;{b}])"),
            ],
            "{model}"
        );
        let code = dronegen_emit::emit(&ir).unwrap();
        assert!(code.starts_with(&format!(
            "// @generated by dronegen-emit from generated/ir/{model}.json (model `{model}`)"
        )));
        for function in ir.functions().iter().filter(|f| f.inputs().len() == 3) {
            let listing = dronegen_emit::listing(&ir, function.name()).unwrap();
            assert!(listing.starts_with(&format!("{model}::{}\n", function.name())));
            assert!(
                listing.contains(&format!("\ninputs:\n  x[{x}]: {labels}\n")),
                "{listing}"
            );
        }
    }
}

#[test]
fn blocks_have_the_documented_functions() {
    let Some(ir) = load("blocks") else {
        eprintln!("generated/ir/blocks.json not present; skipped");
        return;
    };
    let names: Vec<&str> = ir.functions().iter().map(|f| f.name()).collect();
    assert_eq!(
        names,
        [
            "rotation_earth_to_body",
            "euler_rate_matrix",
            "euler_rate_matrix_inverse",
            "gravity_body",
            "velocity_ned",
            "velocity_body",
            "drag_force",
            "rotor_thrust_torque",
            "rotor_forces_moments",
            "allocation_matrix",
            "angular_momentum",
        ]
    );
    let signatures: Vec<String> = signatures(&ir)
        .into_iter()
        .filter(|s| !s.contains("_into("))
        .collect();
    assert_eq!(
        signatures[0],
        "rotation_earth_to_body(euler:&[f64;3])->[f64;9]"
    );
    assert_eq!(
        signatures[3],
        "gravity_body(euler:&[f64;3],mass_gravity:&[f64;2])->[f64;3]"
    );
    let lengths = |function: &str| -> Vec<usize> {
        let function = ir.function(function).expect("the function exists");
        function.inputs().iter().map(|input| input.len()).collect()
    };
    let [n, v, params] = lengths("rotor_thrust_torque")[..] else {
        panic!("rotor_thrust_torque takes rotor speeds, velocity and parameters");
    };
    assert_eq!(
        signatures[7],
        format!(
            "rotor_thrust_torque(rotor_speeds:&[f64;{n}],velocity_body:&[f64;{v}],params:&[f64;{params}])->([f64;{n}],[f64;{n}])"
        )
    );
}

/// A point with every entry in [0.2, 0.8]: generic, away from zero and from
/// the singularities of `tan` and `1/cos`.
fn point(ir: &Ir, function: &str) -> Vec<Vec<f64>> {
    common::uniform_inputs(
        ir.function(function).unwrap(),
        0x1234_5678_9abc_def1,
        0.2,
        0.6,
    )
}

fn eval(ir: &Ir, function: &str, inputs: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let slices: Vec<&[f64]> = inputs.iter().map(Vec::as_slice).collect();
    dronegen_emit::evaluate(ir.function(function).unwrap(), &slices).unwrap()
}

/// Fails naming the entry unless every `got` is within `tolerance` of
/// `want`, relative to `scale`: the size of the terms the entries are made
/// of, so that an entry that cancels is not judged against itself.
fn assert_close(got: &[f64], want: &[f64], tolerance: f64, scale: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (index, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tolerance * scale,
            "{what}[{index}]: got {g:e}, want {w:e} (|difference| {:e} > {tolerance:e} x scale {scale:e})",
            (g - w).abs()
        );
    }
}

/// The largest magnitude of `values`.
fn largest(values: &[f64]) -> f64 {
    values.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

#[test]
fn combined_functions_agree_with_their_parts_and_jacobians_with_finite_differences() {
    for model in ["rigid_body", "quadrotor"] {
        let Some(ir) = load(model) else {
            continue;
        };
        let at = point(&ir, "dynamics");
        let f = eval(&ir, "dynamics", &at);
        let jacobians = eval(&ir, "jacobians", &at);
        let all = eval(&ir, "dynamics_and_jacobians", &at);
        for (k, (part, what)) in [(&f[0], "xdot"), (&jacobians[0], "A"), (&jacobians[1], "B")]
            .into_iter()
            .enumerate()
        {
            let scale = largest(part);
            assert_close(&all[k], part, 1e-14, scale, &format!("{model} {what}"));
        }

        // Column j of A (B) is d f / d x_j (u_j), flat column-major.
        for (input, jacobian) in [(0, &jacobians[0]), (1, &jacobians[1])] {
            let n = at[input].len();
            for j in 0..n {
                let h = 1e-6;
                let mut plus = at.clone();
                let mut minus = at.clone();
                plus[input][j] += h;
                minus[input][j] -= h;
                let fp = eval(&ir, "dynamics", &plus);
                let fm = eval(&ir, "dynamics", &minus);
                let column: Vec<f64> = fp[0]
                    .iter()
                    .zip(&fm[0])
                    .map(|(a, b)| (a - b) / (2.0 * h))
                    .collect();
                let rows = f[0].len();
                let exact = &jacobian[j * rows..(j + 1) * rows];
                // the column's own size, and the rounding of the function
                // values over the step
                let scale = largest(exact).max(largest(&f[0]) * f64::EPSILON / h);
                assert_close(
                    exact,
                    &column,
                    1e-6,
                    scale,
                    &format!("{model} jacobian of input {input}, column {j}"),
                );
            }
        }
    }
}

#[test]
fn real_files_emit_and_view_deterministically() {
    for model in ["rigid_body", "quadrotor", "blocks"] {
        let Some(ir) = load(model) else {
            continue;
        };
        let first = dronegen_emit::emit(&ir).unwrap();
        let again = load(model).map(|ir| dronegen_emit::emit(&ir).unwrap());
        assert_eq!(Some(first), again, "{model}");
        for function in ir.functions() {
            let view =
                |ir: &dronegen_emit::Ir| dronegen_emit::symbolic(ir, function.name()).unwrap();
            let first = view(&ir);
            assert_eq!(
                Some(&first),
                load(model).map(|ir| view(&ir)).as_ref(),
                "{model}"
            );
        }
    }
}
