//! One classical Runge-Kutta (RK4) step of `x_dot = f(x, u)` with its exact
//! Jacobians, composed at run time from `f` and its stage Jacobians by the
//! chain rule (docs/model.md "Discrete step"). Generic over the model: it
//! needs only `(f, A, B)` at a point, so every model with a generated
//! `dynamics_and_jacobians` has a step.
//!
//! With the input held over the step and `h = dt`:
//!
//! ```text
//! k1 = f(x),  k2 = f(x + h/2 k1),  k3 = f(x + h/2 k2),  k4 = f(x + h k3)
//! x_next = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! Stage `i` is evaluated at `X_i = x + c_i k_{i-1}` (`c = 0, h/2, h/2, h`),
//! so its derivatives are `dk_i/dx = A_i (I + c_i dk_{i-1}/dx)` and
//! `dk_i/du = A_i c_i dk_{i-1}/du + B_i`, with `A_i`, `B_i` the model's
//! Jacobians at `(X_i, u)`; then
//!
//! ```text
//! F = I + h/6 (dk1/dx + 2 dk2/dx + 2 dk3/dx + dk4/dx)
//! G =     h/6 (dk1/du + 2 dk2/du + 2 dk3/du + dk4/du)
//! ```
//!
//! The result is exact to rounding: the derivative of the computed step, not
//! an approximation of it. Two compositions of it: [`rk4_step_and_jacobians`]
//! with dense products, for any `(f, A, B)`, and
//! [`rk4_step_and_jacobians_sparse`] over the structural non-zeros of `A`,
//! with the stage rows printed per model by the build step ([`TangentRows`]),
//! which the model types call.
//!
//! Matrices are flat and column-major like the generated functions'
//! (`A[row + N * col]`); their lengths are const parameters that the compiler
//! infers from the arrays and checks against `N` when it compiles a call.

use super::scalar::Real;

/// `out += a * (c s)`: `a` is `N x N`, `s` and `out` are `N x (S / N)`.
///
/// A column of `s` that is entirely zero adds nothing and is skipped: exact,
/// and a model's Jacobian has whole zero columns (the quadrotor's `f` does
/// not depend on the position) that its tangents inherit. The test is per
/// column, so the multiply-adds of a column stay one unrolled vector loop.
#[inline]
fn add_scaled_product<const N: usize, const NN: usize, const S: usize>(
    out: &mut [Real; S],
    a: &[Real; NN],
    c: Real,
    s: &[Real; S],
) {
    for (out_col, s_col) in out.chunks_exact_mut(N).zip(s.chunks_exact(N)) {
        if s_col.iter().all(|&v| v == 0.0) {
            continue;
        }
        for (a_col, &s_kj) in a.chunks_exact(N).zip(s_col) {
            let cs = c * s_kj;
            for (o, &a_ik) in out_col.iter_mut().zip(a_col) {
                *o += a_ik * cs;
            }
        }
    }
}

/// `x + c * k`.
#[inline]
fn offset<const N: usize>(x: &[Real; N], c: Real, k: &[Real; N]) -> [Real; N] {
    core::array::from_fn(|i| x[i] + c * k[i])
}

/// `x + dt/6 (k1 + 2 k2 + 2 k3 + k4)`.
#[inline]
fn combine<const N: usize>(x: &[Real; N], dt: Real, k: [&[Real; N]; 4]) -> [Real; N] {
    let sixth = dt / 6.0;
    core::array::from_fn(|i| x[i] + sixth * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]))
}

/// One RK4 step of `x_dot = f(x)` (the input fixed inside `f`) of length `dt`.
///
/// The same operations in the same order as `crates/sim`'s integrator and
/// as [`rk4_step_and_jacobians`]'s `x_next`, so all three return the same
/// bits over the same `x_dot`.
#[inline]
#[must_use]
pub fn rk4_step<const N: usize>(
    f: impl Fn(&[Real; N]) -> [Real; N],
    x: &[Real; N],
    dt: Real,
) -> [Real; N] {
    let half = dt / 2.0;
    let k = f(x);
    let mut sum = k;
    let mut k = f(&offset(x, half, &k));
    for c in [half, dt] {
        for (s, &k) in sum.iter_mut().zip(&k) {
            *s += 2.0 * k;
        }
        k = f(&offset(x, c, &k));
    }
    let sixth = dt / 6.0;
    core::array::from_fn(|i| x[i] + sixth * (sum[i] + k[i]))
}

/// [`rk4_step`] of `L` states at once, into `out`: `f(x, out)` is the model
/// over `L` states (the generated `dynamics_lanes`, bit for bit the per-call
/// `f` of each, writing every entry of `out`), called once per stage; each
/// state's result is bit for bit [`rk4_step`]'s (the same operations on the
/// same values: the weighted sum of the stages is accumulated in `out` in
/// [`rk4_step`]'s order, `((k1 + 2 k2) + 2 k3) + k4`).
///
/// `k` and `point` are scratch (the current stage's `x_dot` and the next
/// stage's state), so that a batch allocates and clears them once, not per
/// chunk; nothing is read from them.
#[inline]
pub fn rk4_step_lanes<const N: usize, const L: usize>(
    f: impl Fn(&[[Real; N]; L], &mut [[Real; N]; L]),
    x: &[[Real; N]; L],
    dt: Real,
    out: &mut [[Real; N]; L],
    k: &mut [[Real; N]; L],
    point: &mut [[Real; N]; L],
) {
    let half = dt / 2.0;
    f(x, k);
    for (((out, point), x), k) in out.iter_mut().zip(point.iter_mut()).zip(x).zip(&*k) {
        for i in 0..N {
            out[i] = k[i];
            point[i] = x[i] + half * k[i];
        }
    }
    for c in [half, dt] {
        f(point, k);
        for (((out, point), x), k) in out.iter_mut().zip(point.iter_mut()).zip(x).zip(&*k) {
            for i in 0..N {
                out[i] += 2.0 * k[i];
                point[i] = x[i] + c * k[i];
            }
        }
    }
    f(point, k);
    let sixth = dt / 6.0;
    for ((out, x), k) in out.iter_mut().zip(x).zip(&*k) {
        for i in 0..N {
            out[i] = x[i] + sixth * (out[i] + k[i]);
        }
    }
}

/// One RK4 step of `x_dot = f(x)` of length `dt` and its Jacobians
/// `(x_next, F, G)`: `F = d x_next / dx` (`N x N`, `NN = N * N` entries) and
/// `G = d x_next / du` (`N x NU`, `NG = N * NU` entries), flat column-major.
///
/// `f_jacobians(x)` is the model at a fixed input: `(x_dot, A, B)` with
/// `A = d x_dot / dx` (`N x N`) and `B = d x_dot / du` (`N x NU`), flat
/// column-major, as the generated `dynamics_and_jacobians` returns them. It
/// is called four times; the chain rule through the stages costs at most
/// `3 N^2 (N + NU)` multiply-adds on top. `x_next` is bit for bit
/// [`rk4_step`]'s over the `x_dot` of `f_jacobians`.
#[must_use]
pub fn rk4_step_and_jacobians<const N: usize, const NN: usize, const NG: usize>(
    f_jacobians: impl Fn(&[Real; N]) -> ([Real; N], [Real; NN], [Real; NG]),
    x: &[Real; N],
    dt: Real,
) -> ([Real; N], [Real; NN], [Real; NG]) {
    const {
        assert!(NN == N * N, "A and F are N x N");
        assert!(N > 0 && NG % N == 0, "B and G are N x NU");
    };
    let half = dt / 2.0;
    let sixth = dt / 6.0;
    // Stage 1 at x itself: dk1/dx = A1, dk1/du = B1.
    let (k1, mut dk_dx, mut dk_du) = f_jacobians(x);
    // F and G accumulate dt/6 * w_i * dk_i, with w = [1, 2, 2, 1]; F from the identity.
    let mut f = [0.0; NN];
    for diagonal in f.iter_mut().step_by(N + 1) {
        *diagonal = 1.0;
    }
    let mut g = [0.0; NG];
    multiply_add(&mut f, sixth, &dk_dx);
    multiply_add(&mut g, sixth, &dk_du);
    let mut k = [k1; 4];
    for (stage, (c, weight)) in [(half, 2.0), (half, 2.0), (dt, 1.0)]
        .into_iter()
        .enumerate()
    {
        let (k_next, a, b) = f_jacobians(&offset(x, c, &k[stage]));
        // dk/dx = A (I + c dk_prev/dx) and dk/du = B + A (c dk_prev/du).
        let previous_dx = core::mem::replace(&mut dk_dx, a);
        add_scaled_product::<N, NN, NN>(&mut dk_dx, &a, c, &previous_dx);
        let previous_du = core::mem::replace(&mut dk_du, b);
        add_scaled_product::<N, NN, NG>(&mut dk_du, &a, c, &previous_du);
        multiply_add(&mut f, sixth * weight, &dk_dx);
        multiply_add(&mut g, sixth * weight, &dk_du);
        k[stage + 1] = k_next;
    }
    (combine(x, dt, [&k[0], &k[1], &k[2], &k[3]]), f, g)
}

/// `acc += v * m`, entrywise: over a tangent row, whole vector registers
/// when `W` is a multiple of the target's vector width. The rows that the
/// build step prints for [`rk4_step_and_jacobians_sparse`] are sums of these
/// with constant indices, so they compile to straight-line vector code; the
/// dense composition accumulates `F` and `G` with it too.
#[inline(always)]
pub fn multiply_add<const W: usize>(acc: &mut [Real; W], v: Real, m: &[Real; W]) {
    for (a, &m) in acc.iter_mut().zip(m) {
        *a += v * m;
    }
}

/// The stage rows of one model's sparse chain rule
/// ([`rk4_step_and_jacobians_sparse`]), printed per model type by the build
/// step as straight-line code over the IR's patterns of `A` and `B`.
///
/// The stages' derivatives `[dk_i/dx | dk_i/du]` are kept row by row over
/// `W` *slots*: slot `j < NA` is state column `ACTIVE[j]`, the columns where
/// `A` has a structural non-zero (every other column of `dk_i/dx` is zero
/// at every stage, so `F` is the identity there), then the inputs, padded
/// to whole vector registers. Trait functions rather than closures, so that
/// the rows are inlined into the step wherever it is instantiated (the C
/// library's too).
pub trait TangentRows<
    const N: usize,
    const NA: usize,
    const W: usize,
    const NN: usize,
    const NG: usize,
>
{
    /// The state column of each of the first `NA` slots.
    const ACTIVE: [usize; NA];

    /// Stage 1's rows, `[A | B]` over the slots, into the zeroed `t`.
    fn first(a: &[Real; NN], b: &[Real; NG], t: &mut [[Real; W]; N]);

    /// Stage `i`'s rows into `out`, `dk_i/dx = A_i (I + c dk_{i-1}/dx)` and
    /// `dk_i/du = B_i + A_i c dk_{i-1}/du`, from the rows `t` of stage
    /// `i - 1` (row `r` is `[A | B]`'s row plus the sum over the structural
    /// non-zeros `A[r, k]` of `c A[r, k]` times row `k` of `t`); `weight`
    /// times each row is added to `sum`.
    #[allow(
        clippy::too_many_arguments,
        reason = "the two stage matrices, the stage's offset, and three row buffers"
    )]
    fn next(
        a: &[Real; NN],
        b: &[Real; NG],
        c: Real,
        t: &[[Real; W]; N],
        out: &mut [[Real; W]; N],
        weight: Real,
        sum: &mut [[Real; W]; N],
    );
}

/// [`rk4_step_and_jacobians`] over the structural non-zeros of `A`: the
/// same `(x_next, F, G)` to rounding, with `x_next` bit for bit
/// [`rk4_step`]'s over the `x_dot` of `f_jacobians_into`.
///
/// `f_jacobians_into(x, x_dot, A, B)` is the model at a fixed input,
/// writing every entry of `x_dot` and only the structural non-zeros of the
/// flat column-major `A` (`N x N`) and `B` (`N x NU`, `NG = N * NU`), as
/// the generated `dynamics_and_jacobians_into` does; `R` is the model's
/// [`TangentRows`], which every model type implements (each model type's
/// `step_and_jacobians`). The work is `(nnz(A) + N) W` multiply-adds per
/// stage, against `N^2 (N + NU)` for the dense products of
/// [`rk4_step_and_jacobians`].
#[inline]
#[must_use]
pub fn rk4_step_and_jacobians_sparse<
    R: TangentRows<N, NA, W, NN, NG>,
    const N: usize,
    const NA: usize,
    const W: usize,
    const NN: usize,
    const NG: usize,
>(
    f_jacobians_into: impl Fn(&[Real; N], &mut [Real; N], &mut [Real; NN], &mut [Real; NG]),
    x: &[Real; N],
    dt: Real,
) -> ([Real; N], [Real; NN], [Real; NG]) {
    const {
        assert!(NN == N * N, "A and F are N x N");
        assert!(N > 0 && NG % N == 0, "B and G are N x NU");
        assert!(
            NA + NG / N <= W,
            "a row holds the active columns and the inputs"
        );
    };
    let nu = NG / N;
    let half = dt / 2.0;
    let (mut a, mut b) = ([0.0; NN], [0.0; NG]);
    let mut k = [[0.0; N]; 4];
    // Stage 1 at x itself; `sum` accumulates w_i dk_i, w = [1, 2, 2, 1].
    f_jacobians_into(x, &mut k[0], &mut a, &mut b);
    let (mut odd, mut even) = ([[0.0; W]; N], [[0.0; W]; N]);
    R::first(&a, &b, &mut odd);
    let mut sum = odd;
    // Stages 2, 3, 4, each from the rows of the one before, alternating buffers.
    let [k1, k2, k3, k4] = &mut k;
    f_jacobians_into(&offset(x, half, k1), k2, &mut a, &mut b);
    R::next(&a, &b, half, &odd, &mut even, 2.0, &mut sum);
    f_jacobians_into(&offset(x, half, k2), k3, &mut a, &mut b);
    R::next(&a, &b, half, &even, &mut odd, 2.0, &mut sum);
    f_jacobians_into(&offset(x, dt, k3), k4, &mut a, &mut b);
    R::next(&a, &b, dt, &odd, &mut even, 1.0, &mut sum);
    let sixth = dt / 6.0;
    let mut f = [0.0; NN];
    for diagonal in f.iter_mut().step_by(N + 1) {
        *diagonal = 1.0;
    }
    let mut g = [0.0; NG];
    for (r, sum_row) in sum.iter().enumerate() {
        for (slot, &col) in R::ACTIVE.iter().enumerate() {
            f[r + N * col] += sixth * sum_row[slot];
        }
        for j in 0..nu {
            g[r + N * j] = sixth * sum_row[NA + j];
        }
    }
    (combine(x, dt, [&k[0], &k[1], &k[2], &k[3]]), f, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x_dot = A x + B u` with `A = [[0, 1], [-4, -0.5]]`, `B = [0, 2]`: RK4
    /// is the degree-4 Taylor polynomial of `exp(h A)`, so `F = I + hA +
    /// (hA)^2/2 + (hA)^3/6 + (hA)^4/24` and `G = h (I + hA/2 + (hA)^2/6 +
    /// (hA)^3/24) B`, written out here with plain 2x2 products.
    #[test]
    fn linear_system_gives_the_taylor_polynomial() {
        let a = [0.0, -4.0, 1.0, -0.5]; // column-major
        let b = [0.0, 2.0];
        let u = 0.3;
        let f = |x: &[Real; 2]| {
            let xdot = [
                a[0] * x[0] + a[2] * x[1] + b[0] * u,
                a[1] * x[0] + a[3] * x[1] + b[1] * u,
            ];
            (xdot, a, b)
        };
        let h = 0.1;
        let mul = |p: &[Real; 4], q: &[Real; 4]| {
            [
                p[0] * q[0] + p[2] * q[1],
                p[1] * q[0] + p[3] * q[1],
                p[0] * q[2] + p[2] * q[3],
                p[1] * q[2] + p[3] * q[3],
            ]
        };
        let ha = a.map(|v| h * v);
        let ha2 = mul(&ha, &ha);
        let ha3 = mul(&ha2, &ha);
        let ha4 = mul(&ha3, &ha);
        let eye = [1.0, 0.0, 0.0, 1.0];
        let expected_f: [Real; 4] =
            core::array::from_fn(|i| eye[i] + ha[i] + ha2[i] / 2.0 + ha3[i] / 6.0 + ha4[i] / 24.0);
        let series: [Real; 4] =
            core::array::from_fn(|i| eye[i] + ha[i] / 2.0 + ha2[i] / 6.0 + ha3[i] / 24.0);
        let expected_g = [
            h * (series[0] * b[0] + series[2] * b[1]),
            h * (series[1] * b[0] + series[3] * b[1]),
        ];
        let x = [0.7, -1.1];
        let (x_next, big_f, big_g) = rk4_step_and_jacobians(f, &x, h);
        for (got, want) in big_f
            .iter()
            .zip(&expected_f)
            .chain(big_g.iter().zip(&expected_g))
        {
            assert!(
                (got - want).abs() < 8.0 * Real::EPSILON,
                "{big_f:?} {big_g:?}"
            );
        }
        // The step of a linear system is linear: x_next = F x + G u.
        for i in 0..2 {
            let linear = big_f[i] * x[0] + big_f[i + 2] * x[1] + big_g[i] * u;
            assert!(
                (x_next[i] - linear).abs() < 8.0 * Real::EPSILON,
                "{x_next:?}"
            );
        }
        assert_eq!(rk4_step(|x| f(x).0, &x, h), x_next);
    }
}
