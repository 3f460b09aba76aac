//! `A` and `B` by central differences of the generated `f`: 2 * (12 + 4)
//! evaluations, the baseline a Jacobian generator has to beat; and the RK4
//! step's `F` and `G` by central differences of the step over the generated
//! `f` (2 * (12 + 4) + 1 steps, four `f` each). The differences are the
//! workspace's one implementation,
//! [`dronegen_tests::finite_difference::central_difference`].

use drone_dynamics::Quadrotor;
use dronegen_tests::finite_difference::central_difference;

/// `cbrt(f64::EPSILON)`: the step that balances truncation (`h^2`) and
/// rounding (`eps / h`) errors of a central difference (relative to
/// `max(1, |x_j|)`).
pub const RELATIVE_STEP: f64 = 6.055_454_452_393_343e-6;

/// `(A, B)` of `model.dynamics` at `(x, u)`, dense column-major (`A[row + 12 * col]`).
#[must_use]
pub fn jacobians(model: &Quadrotor, x: &[f64; 12], u: &[f64; 4]) -> ([f64; 144], [f64; 48]) {
    let a = central_difference(|x| model.dynamics(x, u), x, RELATIVE_STEP);
    let b = central_difference(|u| model.dynamics(x, u), u, RELATIVE_STEP);
    let (mut a_flat, mut b_flat) = ([0.0; 144], [0.0; 48]);
    a_flat.copy_from_slice(a.as_slice());
    b_flat.copy_from_slice(b.as_slice());
    (a_flat, b_flat)
}

/// `(x_next, F, G)` of one RK4 step of length `dt` over the generated `f`
/// ([`Quadrotor::step`]), `F` and `G` by central differences of that step,
/// dense column-major (`F[row + 12 * col]`).
#[must_use]
pub fn step_jacobians(
    model: &Quadrotor,
    x: &[f64; 12],
    u: &[f64; 4],
    dt: f64,
) -> ([f64; 12], [f64; 144], [f64; 48]) {
    let x_next = model.step(x, u, dt);
    let f = central_difference(|x| model.step(x, u, dt), x, RELATIVE_STEP);
    let g = central_difference(|u| model.step(x, u, dt), u, RELATIVE_STEP);
    let (mut f_flat, mut g_flat) = ([0.0; 144], [0.0; 48]);
    f_flat.copy_from_slice(f.as_slice());
    g_flat.copy_from_slice(g.as_slice());
    (x_next, f_flat, g_flat)
}

#[cfg(test)]
mod tests {
    #[test]
    fn relative_step_is_the_cube_root_of_epsilon() {
        assert!((super::RELATIVE_STEP - f64::EPSILON.cbrt()).abs() < 1e-20);
    }
}
