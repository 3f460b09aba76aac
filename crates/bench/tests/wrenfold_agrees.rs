//! wrenfold's generated Rust (`crates/bench/wrenfold/quadrotor.rs`), derived
//! from docs/model.md independently of the CasADi derivation, computes the
//! generated `drone_dynamics::quadrotor` numbers: every point of the
//! benchmark ring (tilted, moving, spinning, unequal rotor speeds) on two
//! non-default airframes, with every parameter term live.
//!
//! Tolerance, per entry of `f`, `A` and `B`, against the generated Rust `g`:
//! `1e-12` relative, above a rounding floor of 16 ulp of the entry's row
//! ([`assert_close`]). Two algorithms of the same formulas differ by rounding
//! only. The structural zeros are the same in both.

use drone_dynamics::{Quadrotor, QuadrotorParams, quadrotor, rotor, state};
use dronegen_bench::operating_point::{self, Ring};
use dronegen_bench::wrenfold_quadrotor;

/// Relative tolerance of each entry.
const TOLERANCE: f64 = 1e-12;

/// 16 ulp of a row's largest entry: see [`assert_close`].
const ROUNDING_FLOOR: f64 = 16.0 * f64::EPSILON;

/// The benchmark airframe (`CT1`, `CT2`, `CQ1`, `CQ2`, `Jxz` non-zero) and a
/// heavier one with other values for these, `Jxz` of the other sign and
/// larger, and a thrust polynomial that rises with inflow (the defaults for
/// any parameter not named here).
fn airframes() -> [QuadrotorParams; 2] {
    #[allow(
        clippy::needless_update,
        reason = "every field is set today; the update gives a parameter added to the model its default"
    )]
    let heavy = QuadrotorParams {
        m: 2.3,
        g: 9.7803,
        jx: 0.031,
        jy: 0.027,
        jz: 0.052,
        jxz: -1.5e-3,
        jp: 1.1e-4,
        l: 0.45,
        d: 0.305,
        rho: 1.1,
        ct0: 0.12,
        ct1: 0.03,
        ct2: -0.05,
        cq0: 0.008,
        cq1: 0.004,
        cq2: -0.003,
        kc: 0.15,
        ..QuadrotorParams::default()
    };
    let params = [operating_point::params(), heavy];
    for p in &params {
        assert!(
            Quadrotor::new(*p).is_ok(),
            "test airframe {p:?} is not valid"
        );
    }
    params
}

/// Fails naming the entry unless every entry of the column-major `actual`
/// is within `1e-12 |g| + 16 eps s_i` of the generated `expected` `g`, where
/// `s_i` is the largest `|g|` of its row `i`; returns the largest `|w - g| / |g|`.
///
/// The second term is the rounding floor of a sum whose terms are as large as
/// the row's largest entry: an entry that cancels to a millionth of its row
/// (`A[p, w]` at a point of the ring) keeps an absolute error of a few
/// 1e-17 of the row in either algorithm, which is large relative to itself.
/// For `f`, a column, the row is the entry itself: strictly relative.
///
/// The rows are the state's; `columns` labels the columns (empty for a
/// vector), so a failure names the entry as `A[w, q]`, and the file to update.
fn assert_close(what: &str, columns: &[&str], actual: &[f64], expected: &[f64]) -> f64 {
    let rows = state::LEN;
    assert_eq!(actual.len(), expected.len(), "{what}: lengths");
    let row_scale: Vec<f64> = (0..rows)
        .map(|row| {
            expected[row..]
                .iter()
                .step_by(rows)
                .fold(0.0_f64, |scale, g| scale.max(g.abs()))
        })
        .collect();
    let mut worst = 0.0_f64;
    for (k, (&w, &g)) in actual.iter().zip(expected).enumerate() {
        let (row, col) = (k % rows, k / rows);
        let bound = TOLERANCE * g.abs() + ROUNDING_FLOOR * row_scale[row];
        let entry = match columns.get(col) {
            Some(column) => format!("{}, {column}", state::LABELS[row]),
            None => state::LABELS[row].to_owned(),
        };
        assert!(
            (w - g).abs() <= bound,
            "codegen/export_wrenfold.py (wrenfold's transcription of docs/model.md) disagrees \
             with the generated quadrotor: {what}[{entry}]: wrenfold {w:e}, generated {g:e} \
             (|difference| {:e} > {bound:e}). If the model changed on purpose, update its \
             equations there and run `make generate`.",
            (w - g).abs()
        );
        if g != 0.0 {
            worst = worst.max((w - g).abs() / g.abs());
        }
    }
    worst
}

#[test]
fn wrenfold_matches_generated_dynamics_and_jacobians() {
    let ring = Ring::new();
    let mut worst = [0.0_f64; 4];
    for (airframe, params) in airframes().iter().enumerate() {
        let params = params.to_array();
        for (k, (x, u)) in ring.points().enumerate() {
            let at = |what: &str| format!("airframe {airframe}, point {k}: {what}");
            let f = quadrotor::dynamics(x, u, &params);
            let w = wrenfold_quadrotor::dynamics(x, u, &params);
            worst[0] = worst[0].max(assert_close(&at("f"), &[], &w, &f));

            let (f, a, b) = quadrotor::dynamics_and_jacobians(x, u, &params);
            let (wf, wa, wb) = wrenfold_quadrotor::dynamics_and_jacobians(x, u, &params);
            worst[1] = worst[1].max(assert_close(&at("f of f_A_B"), &[], &wf, &f));
            worst[2] = worst[2].max(assert_close(&at("A"), &state::LABELS, &wa, &a));
            worst[3] = worst[3].max(assert_close(&at("B"), &rotor::LABELS, &wb, &b));
        }
    }
    println!(
        "wrenfold: worst relative error f {:e}, f of f_A_B {:e}, A {:e}, B {:e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

/// The generated Jacobians and wrenfold's have the same structural zeros:
/// neither anchor does work the other skips.
#[test]
fn wrenfold_has_the_generated_sparsity() {
    let ring = Ring::new();
    let params = operating_point::params().to_array();
    const LEN: usize = quadrotor::JACOBIANS_A_LEN + quadrotor::JACOBIANS_B_LEN;
    let (mut ours, mut theirs) = ([false; LEN], [false; LEN]);
    for (x, u) in ring.points() {
        let (_, a, b) = quadrotor::dynamics_and_jacobians(x, u, &params);
        let (_, wa, wb) = wrenfold_quadrotor::dynamics_and_jacobians(x, u, &params);
        for (k, (g, w)) in a.iter().chain(&b).zip(wa.iter().chain(&wb)).enumerate() {
            ours[k] |= *g != 0.0;
            theirs[k] |= *w != 0.0;
        }
    }
    assert_eq!(ours, theirs);
    let count = |pattern: &[bool]| pattern.iter().filter(|&&nonzero| nonzero).count();
    let a = quadrotor::JACOBIANS_A_LEN;
    assert_eq!(
        (count(&ours[..a]), count(&ours[a..])),
        (
            quadrotor::JACOBIANS_A_NONZEROS,
            quadrotor::JACOBIANS_B_NONZEROS
        ),
        "every structural non-zero of the IR is non-zero somewhere on the ring"
    );
}
