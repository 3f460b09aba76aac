//! The generated Jacobians `A = df/dx`, `B = df/du` of both models against
//! central finite differences of the generated `f` and against the
//! oracle's own derivatives (forward-mode AD); the combined function against
//! the separate ones; the column-major layout of the flat arrays.

use drone_dynamics::{
    Quadrotor, QuadrotorParams, RigidBody, RigidBodyParams, quadrotor, rigid_body,
};
use dronegen_tests::compare::assert_agrees_with_oracle;
use dronegen_tests::finite_difference::{central_difference, five_point_difference, step};
use dronegen_tests::oracle::{self, Airframe, MassProperties};
use dronegen_tests::{SplitMix64, sampling};
use nalgebra::{SMatrix, SVector};

/// Random points per model.
const SAMPLES: usize = 300;

/// A finite-difference scheme and how closely it must agree.
struct Scheme {
    name: &'static str,
    /// Step relative to `max(1, |x_j|)`.
    rel_step: f64,
    /// Largest error allowed beyond the scheme's own round-off, relative to
    /// `max(|A_ij|, ROW_FLOOR * max_j |[A B]_ij|)`.
    tolerance: f64,
}

/// Central differences, step `1e-6`: agreement to `1e-6` (observed raw
/// errors, round-off included, up to about `1e-5` of small entries).
const CENTRAL: Scheme = Scheme {
    name: "central",
    rel_step: 1e-6,
    tolerance: 1e-6,
};

/// The five-point stencil, step `1e-3`: truncation and round-off near
/// `1e-12` of the function's scale, so it checks much tighter (observed
/// about `1e-8`, the truncation error at angles near `pi`).
const FIVE_POINT: Scheme = Scheme {
    name: "five-point",
    rel_step: 1e-3,
    tolerance: 1e-7,
};

/// Entries far below the largest one of their row are measured against this
/// fraction of it: their finite difference is mostly round-off of the big ones.
const ROW_FLOOR: f64 = 1e-3;

/// The round-off of a difference quotient of `f_i` with step `h` is about
/// `eps * m_i / h`, where `m_i` is the size of the terms `f_i` is summed from
/// ([`term_sizes`]); this many times that is not counted as error.
const ROUNDOFF_MARGIN: f64 = 16.0;

/// The size of the terms each `f_i` is computed from, estimated as
/// `|f_i| + sum_j |A_ij| max(1, |x_j|) + sum_k |B_ik| max(1, |u_k|)`: near a
/// cancellation `f_i` is small but its rounding error is not.
fn term_sizes<const C: usize>(
    f: &[f64; 12],
    a: &SMatrix<f64, 12, 12>,
    b: &SMatrix<f64, 12, C>,
    x: &[f64; 12],
    u: &[f64; C],
) -> [f64; 12] {
    core::array::from_fn(|i| {
        let from_x: f64 = (0..12).map(|j| a[(i, j)].abs() * x[j].abs().max(1.0)).sum();
        let from_u: f64 = (0..C).map(|k| b[(i, k)].abs() * u[k].abs().max(1.0)).sum();
        f[i].abs() + from_x + from_u
    })
}

/// Worst error of `analytic` against `numeric` (see [`Scheme::tolerance`])
/// and its entry `(i, j)`.
fn jacobian_error<const C: usize>(
    analytic: &SMatrix<f64, 12, C>,
    numeric: &SMatrix<f64, 12, C>,
    row_scale: &[f64; 12],
    term_size: &[f64; 12],
    steps: &[f64; C],
) -> (f64, usize, usize) {
    let mut worst = (0.0_f64, 0, 0);
    for i in 0..12 {
        for j in 0..C {
            let scale = analytic[(i, j)].abs().max(ROW_FLOOR * row_scale[i]);
            let roundoff = ROUNDOFF_MARGIN * f64::EPSILON * term_size[i] / steps[j];
            let diff = (analytic[(i, j)] - numeric[(i, j)]).abs();
            let err = if diff <= roundoff {
                0.0
            } else {
                (diff - roundoff) / scale
            };
            if err.is_nan() || err > worst.0 {
                worst = (err, i, j);
            }
        }
    }
    worst
}

/// `max_j |[A B]_ij|` for each row `i`.
fn row_scales<const C: usize>(a: &SMatrix<f64, 12, 12>, b: &SMatrix<f64, 12, C>) -> [f64; 12] {
    core::array::from_fn(|i| a.row(i).amax().max(b.row(i).amax()))
}

/// A generated `dynamics(x, u, params)`.
type Dynamics<const NU: usize, const NP: usize> =
    fn(&[f64; 12], &[f64; NU], &[f64; NP]) -> [f64; 12];

/// A generated `jacobians(x, u, params) -> (A, B)`, flat column-major.
type Jacobians<const NU: usize, const NB: usize, const NP: usize> =
    fn(&[f64; 12], &[f64; NU], &[f64; NP]) -> ([f64; 144], [f64; NB]);

/// Checks A and B of one point against finite differences of `f` with both
/// schemes; returns the worst error of each (central, five-point), then the
/// same with round-off counted as error.
fn check_point<const NU: usize, const NB: usize, const NP: usize>(
    label: &str,
    f: Dynamics<NU, NP>,
    jac: Jacobians<NU, NB, NP>,
    x: &[f64; 12],
    u: &[f64; NU],
    params: &[f64; NP],
) -> [f64; 4] {
    let (a_flat, b_flat) = jac(x, u, params);
    let a = SMatrix::<f64, 12, 12>::from_column_slice(&a_flat);
    let b = SMatrix::<f64, 12, NU>::from_column_slice(&b_flat);
    let f0 = f(x, u, params);
    let scales = row_scales(&a, &b);
    let sizes = term_sizes(&f0, &a, &b, x, u);
    let mut worst = [0.0; 4];
    for (k, scheme) in [CENTRAL, FIVE_POINT].iter().enumerate() {
        let (a_fd, b_fd) = if k == 0 {
            (
                central_difference(|x: &[f64; 12]| f(x, u, params), x, scheme.rel_step),
                central_difference(|u: &[f64; NU]| f(x, u, params), u, scheme.rel_step),
            )
        } else {
            (
                five_point_difference(|x: &[f64; 12]| f(x, u, params), x, scheme.rel_step),
                five_point_difference(|u: &[f64; NU]| f(x, u, params), u, scheme.rel_step),
            )
        };
        let x_steps = x.map(|v| step(v, scheme.rel_step));
        let u_steps = u.map(|v| step(v, scheme.rel_step));
        let (ea, ia, ja) = jacobian_error(&a, &a_fd, &scales, &sizes, &x_steps);
        let (eb, ib, jb) = jacobian_error(&b, &b_fd, &scales, &sizes, &u_steps);
        assert!(
            ea <= scheme.tolerance,
            "{label}: A[{ia},{ja}] = {:e} but {} difference {:e} (error {ea:e})\n x = {x:?}\n u = {u:?}\n params = {params:?}",
            a[(ia, ja)],
            scheme.name,
            a_fd[(ia, ja)]
        );
        assert!(
            eb <= scheme.tolerance,
            "{label}: B[{ib},{jb}] = {:e} but {} difference {:e} (error {eb:e})\n x = {x:?}\n u = {u:?}\n params = {params:?}",
            b[(ib, jb)],
            scheme.name,
            b_fd[(ib, jb)]
        );
        worst[k] = ea.max(eb);
        // For the record only: the error with the round-off counted too.
        let raw_a = jacobian_error(&a, &a_fd, &scales, &[0.0; 12], &x_steps).0;
        let raw_b = jacobian_error(&b, &b_fd, &scales, &[0.0; 12], &u_steps).0;
        worst[2 + k] = raw_a.max(raw_b);
    }
    worst
}

#[test]
fn quadrotor_jacobians_match_finite_differences() {
    let mut rng = SplitMix64::new(0x1ac_0001);
    let mut worst = [0.0_f64; 4];
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let mut x = sampling::state(&mut rng);
        let mut u = sampling::rotor_speeds(&mut rng, &airframe);
        // Now and then a stopped rotor (the thrust polynomial is multiplied
        // out, so n = 0 is smooth) or no inflow.
        if k % 10 == 0 {
            u[(k / 10) % 4] = 0.0;
        }
        if k % 7 == 0 {
            x[8] = 0.0;
        }
        let label = format!("quadrotor sample {k}");
        let err = check_point(
            &label,
            quadrotor::dynamics,
            quadrotor::jacobians,
            &x,
            &u,
            &airframe.to_array(),
        );
        worst = core::array::from_fn(|i| worst[i].max(err[i]));
    }
    eprintln!(
        "quadrotor jacobians over {SAMPLES} samples: worst error beyond round-off {:.2e} (central), {:.2e} (five-point); with round-off {:.2e}, {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

#[test]
fn rigid_body_jacobians_match_finite_differences() {
    let mut rng = SplitMix64::new(0x1ac_0002);
    let mut worst = [0.0_f64; 4];
    for k in 0..SAMPLES {
        let body = sampling::mass_properties(&mut rng);
        let x = sampling::state(&mut rng);
        let u = sampling::wrench(&mut rng, &body);
        let label = format!("rigid_body sample {k}");
        let err = check_point(
            &label,
            rigid_body::dynamics,
            rigid_body::jacobians,
            &x,
            &u,
            &body.to_array(),
        );
        worst = core::array::from_fn(|i| worst[i].max(err[i]));
    }
    eprintln!(
        "rigid_body jacobians over {SAMPLES} samples: worst error beyond round-off {:.2e} (central), {:.2e} (five-point); with round-off {:.2e}, {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

/// Largest error of the generated `[A B]` against the oracle's, relative to
/// the largest entry of each row of the oracle's `[A B]` (one row is one
/// `x_dot` entry, so its derivatives share a unit per unit of `x`, `u`), and
/// the entry `(i, j)` (`j >= 12`: column `j - 12` of `B`).
fn row_relative_error<const C: usize>(
    a: &[f64; 144],
    b: &[f64],
    oracle_a: &SMatrix<f64, 12, 12>,
    oracle_b: &SMatrix<f64, 12, C>,
) -> (f64, usize, usize) {
    let scales = row_scales(oracle_a, oracle_b);
    let mut worst = (0.0_f64, 0, 0);
    for i in 0..12 {
        let entries = (0..12)
            .map(|j| (a[i + 12 * j], oracle_a[(i, j)]))
            .chain((0..C).map(|k| (b[i + 12 * k], oracle_b[(i, k)])));
        for (j, (got, expected)) in entries.enumerate() {
            let err = (got - expected).abs() / scales[i].max(1e-300);
            if err.is_nan() || err > worst.0 {
                worst = (err, i, j);
            }
        }
    }
    worst
}

/// Largest error of the generated `A`, `B` against the oracle's forward-mode
/// derivatives, relative to the largest entry of each row: both are exact up
/// to rounding, so this is as tight as the `f` comparison.
const ORACLE_TOLERANCE: f64 = 1e-10;

#[test]
fn quadrotor_jacobians_match_oracle() {
    let mut rng = SplitMix64::new(0x1ac_0005);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let params = sampling::airframe(&mut rng);
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &params);
        let (a, b) = quadrotor::jacobians(&x, &u, &params.to_array());
        let (_, oracle_a, oracle_b) =
            oracle::quadrotor::linearization(&x, &u, &Airframe::from(&params));
        let (err, i, j) = row_relative_error(&a, &b, &oracle_a, &oracle_b);
        assert_agrees_with_oracle(
            "quadrotor jacobians",
            oracle::quadrotor::SOURCE,
            err,
            ORACLE_TOLERANCE,
            || format!("sample {k}, [A B][{i},{j}]\n x = {x:?}\n u = {u:?}\n params = {params:?}"),
        );
        worst = worst.max(err);
    }
    eprintln!("quadrotor jacobians vs oracle AD: worst row-relative error {worst:.2e}");
}

#[test]
fn rigid_body_jacobians_match_oracle() {
    let mut rng = SplitMix64::new(0x1ac_0006);
    let mut worst = 0.0_f64;
    for k in 0..SAMPLES {
        let params = sampling::mass_properties(&mut rng);
        let x = sampling::state(&mut rng);
        let u = sampling::wrench(&mut rng, &params);
        let (a, b) = rigid_body::jacobians(&x, &u, &params.to_array());
        let (_, oracle_a, oracle_b) =
            oracle::rigid_body::linearization(&x, &u, &MassProperties::from(&params));
        let (err, i, j) = row_relative_error(&a, &b, &oracle_a, &oracle_b);
        assert_agrees_with_oracle(
            "rigid_body jacobians",
            oracle::rigid_body::SOURCE,
            err,
            ORACLE_TOLERANCE,
            || format!("sample {k}, [A B][{i},{j}]\n x = {x:?}\n u = {u:?}\n params = {params:?}"),
        );
        worst = worst.max(err);
    }
    eprintln!("rigid_body jacobians vs oracle AD: worst row-relative error {worst:.2e}");
}

/// Largest `|a - b| / max(|b|, tiny)` over two equally long slices, and
/// whether they are identical bit for bit.
fn combined_error(a: &[f64], b: &[f64]) -> (f64, bool) {
    let identical = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    let err = a
        .iter()
        .zip(b)
        .map(|(x, y)| {
            if x == y {
                0.0
            } else {
                (x - y).abs() / y.abs().max(1e-300)
            }
        })
        .fold(0.0_f64, f64::max);
    (err, identical)
}

/// `dynamics_and_jacobians` may share terms differently than the separate
/// functions, so it is allowed round-off, not more.
const COMBINED_TOLERANCE: f64 = 1e-14;

#[test]
fn combined_function_equals_separate_ones() {
    let mut rng = SplitMix64::new(0x1ac_0003);
    let (mut worst, mut all_identical) = (0.0_f64, true);
    for k in 0..SAMPLES {
        let airframe = sampling::airframe(&mut rng);
        let params = airframe.to_array();
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &airframe);
        let (f, a, b) = quadrotor::dynamics_and_jacobians(&x, &u, &params);
        let f1 = quadrotor::dynamics(&x, &u, &params);
        let (a1, b1) = quadrotor::jacobians(&x, &u, &params);
        for (what, got, separate) in [
            ("f", &f[..], &f1[..]),
            ("A", &a[..], &a1[..]),
            ("B", &b[..], &b1[..]),
        ] {
            let (err, identical) = combined_error(got, separate);
            assert!(
                err <= COMBINED_TOLERANCE,
                "quadrotor sample {k}: combined {what} differs by {err:e}"
            );
            worst = worst.max(err);
            all_identical &= identical;
        }

        let body = sampling::mass_properties(&mut rng);
        let params = body.to_array();
        let w = sampling::wrench(&mut rng, &body);
        let (f, a, b) = rigid_body::dynamics_and_jacobians(&x, &w, &params);
        let f1 = rigid_body::dynamics(&x, &w, &params);
        let (a1, b1) = rigid_body::jacobians(&x, &w, &params);
        for (what, got, separate) in [
            ("f", &f[..], &f1[..]),
            ("A", &a[..], &a1[..]),
            ("B", &b[..], &b1[..]),
        ] {
            let (err, identical) = combined_error(got, separate);
            assert!(
                err <= COMBINED_TOLERANCE,
                "rigid_body sample {k}: combined {what} differs by {err:e}"
            );
            worst = worst.max(err);
            all_identical &= identical;
        }
    }
    eprintln!(
        "dynamics_and_jacobians vs separate: worst relative difference {worst:.2e}, bit-identical: {all_identical}"
    );
}

/// The flat arrays are column-major, `A[row + 12*col]`: checked on entries
/// whose value is known by hand, and against the nalgebra wrappers.
#[test]
#[allow(clippy::identity_op, clippy::erasing_op)] // `row + col * 12` written out
fn flat_jacobians_are_column_major() {
    let model = Quadrotor::new(QuadrotorParams::default()).expect("defaults are valid");
    let g = model.params().g;
    let trim = model.hover_trim();
    let (a, b) = model.jacobians(&trim.x, &trim.u);
    // Row p_n_dot, column u: d(p_n_dot)/du = 1 at level attitude; the
    // transposed entry (row u_dot, column p_n) is 0 (nothing depends on position).
    assert_eq!(a[0 + 6 * 12], 1.0, "A[0,6] must be at flat index 0 + 6*12");
    assert_eq!(a[6 + 0 * 12], 0.0, "A[6,0] must be at flat index 6 + 0*12");
    // Row u_dot, column theta: -g; row theta_dot, column u: 0.
    assert!(
        (a[6 + 4 * 12] + g).abs() < 1e-12,
        "A[6,4] = -g at flat index 6 + 4*12"
    );
    assert_eq!(a[4 + 6 * 12], 0.0);
    // B[8, i] = -2 k n_h / m < 0 at flat index 8 + 12*i; B is 12 x 4.
    for i in 0..4 {
        assert!(
            b[8 + 12 * i] < 0.0,
            "B[8,{i}] must be negative at flat index 8 + 12*{i}"
        );
    }

    let mut rng = SplitMix64::new(0x1ac_0004);
    for _ in 0..20 {
        let x = sampling::state(&mut rng);
        let u = sampling::rotor_speeds(&mut rng, &QuadrotorParams::default());
        let (a, b) = model.jacobians(&x, &u);
        let (am, bm) = model.jacobian_matrices(&SVector::from(x), &SVector::from(u));
        for row in 0..12 {
            for col in 0..12 {
                assert_eq!(
                    am[(row, col)],
                    a[row + col * 12],
                    "quadrotor A({row},{col})"
                );
            }
            for col in 0..4 {
                assert_eq!(
                    bm[(row, col)],
                    b[row + col * 12],
                    "quadrotor B({row},{col})"
                );
            }
        }
        assert_eq!(
            model.dynamics_vector(&SVector::from(x), &SVector::from(u)),
            SVector::from(model.dynamics(&x, &u))
        );
    }

    let rigid = RigidBody::new(RigidBodyParams::default()).expect("defaults are valid");
    for _ in 0..20 {
        let x = sampling::state(&mut rng);
        let w = sampling::wrench(&mut rng, &RigidBodyParams::default());
        let (a, b) = rigid.jacobians(&x, &w);
        let (am, bm) = rigid.jacobian_matrices(&SVector::from(x), &SVector::from(w));
        for row in 0..12 {
            for col in 0..12 {
                assert_eq!(
                    am[(row, col)],
                    a[row + col * 12],
                    "rigid_body A({row},{col})"
                );
            }
            for col in 0..6 {
                assert_eq!(
                    bm[(row, col)],
                    b[row + col * 12],
                    "rigid_body B({row},{col})"
                );
            }
        }
        assert_eq!(
            rigid.dynamics_vector(&SVector::from(x), &SVector::from(w)),
            SVector::from(rigid.dynamics(&x, &w))
        );
    }
    // The rigid body's B (12 x 6): d(u_dot)/dX = 1/m at flat index 6 + 0*12,
    // d(p_dot)/dL = 1/Jx (Jxz = 0) at flat index 9 + 3*12, and the
    // transposed position 3 + 9*12 would be out of range of a 12 x 6 matrix.
    let (_, b) = rigid.jacobians(&[0.0; 12], &[0.0; 6]);
    let body = rigid.params();
    assert_eq!(
        body.jxz, 0.0,
        "the default airframe has no product of inertia"
    );
    assert!((b[6 + 0 * 12] - 1.0 / body.m).abs() < 1e-15);
    assert!((b[9 + 3 * 12] - 1.0 / body.jx).abs() < 1e-12);
    assert_eq!(b[3 + 0 * 12], 0.0);
}

/// What the `_into` methods must leave where the IR has no structural
/// non-zero: the arrays are filled with it before the call.
const UNTOUCHED: f64 = -7.5;

/// `jacobians_into` and `dynamics_and_jacobians_into` of both model types
/// write exactly the structural non-zeros of the IR (the positions come from
/// the IR, not from the generated code), with the bits of the array-returning
/// methods, and leave every other entry as the caller left it.
#[test]
fn into_methods_write_the_structural_nonzeros_only() {
    fn check<const NB: usize>(
        model: &str,
        returned: ([f64; 12], [f64; 144], [f64; NB]),
        separate: ([f64; 144], [f64; NB]),
        into: impl Fn(&mut [f64; 12], &mut [f64; 144], &mut [f64; NB]),
        into_separate: impl Fn(&mut [f64; 144], &mut [f64; NB]),
    ) {
        let ir = dronegen_tests::ir::load(model);
        let expect = |name: &str, output: &str, rows: usize, dense: &[f64]| -> Vec<f64> {
            let mut want = vec![UNTOUCHED; dense.len()];
            for (row, col) in dronegen_tests::ir::nonzero_positions(&ir, name, output) {
                want[row + rows * col] = dense[row + rows * col];
            }
            want
        };
        let bits = |values: &[f64]| -> Vec<u64> { values.iter().map(|v| v.to_bits()).collect() };
        let (mut f, mut a, mut b) = ([UNTOUCHED; 12], [UNTOUCHED; 144], [UNTOUCHED; NB]);
        into(&mut f, &mut a, &mut b);
        let name = "dynamics_and_jacobians";
        assert_eq!(bits(&f), bits(&returned.0), "{model}::{name}_into f");
        assert_eq!(
            bits(&a),
            bits(&expect(name, "A", 12, &returned.1)),
            "{model}::{name}_into A"
        );
        assert_eq!(
            bits(&b),
            bits(&expect(name, "B", 12, &returned.2)),
            "{model}::{name}_into B"
        );
        let (mut a, mut b) = ([UNTOUCHED; 144], [UNTOUCHED; NB]);
        into_separate(&mut a, &mut b);
        let name = "jacobians";
        assert_eq!(
            bits(&a),
            bits(&expect(name, "A", 12, &separate.0)),
            "{model}::{name}_into A"
        );
        assert_eq!(
            bits(&b),
            bits(&expect(name, "B", 12, &separate.1)),
            "{model}::{name}_into B"
        );
    }
    let mut rng = SplitMix64::new(0x1a70_0000_0000_0001);
    for _ in 0..20 {
        let params = sampling::airframe(&mut rng);
        let model = Quadrotor::new(params).expect("sampled airframes are valid");
        let (x, u) = (
            sampling::state(&mut rng),
            sampling::rotor_speeds(&mut rng, &params),
        );
        check(
            "quadrotor",
            model.dynamics_and_jacobians(&x, &u),
            model.jacobians(&x, &u),
            |f, a, b| model.dynamics_and_jacobians_into(&x, &u, f, a, b),
            |a, b| model.jacobians_into(&x, &u, a, b),
        );
        let body = sampling::mass_properties(&mut rng);
        let rigid = RigidBody::new(body).expect("sampled mass properties are valid");
        let (x, w) = (sampling::state(&mut rng), sampling::wrench(&mut rng, &body));
        check(
            "rigid_body",
            rigid.dynamics_and_jacobians(&x, &w),
            rigid.jacobians(&x, &w),
            |f, a, b| rigid.dynamics_and_jacobians_into(&x, &w, f, a, b),
            |a, b| rigid.jacobians_into(&x, &w, a, b),
        );
    }
}
