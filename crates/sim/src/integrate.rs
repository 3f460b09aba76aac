//! The fixed-step integrator: classical RK4 with the input held over the step.

use drone_dynamics::{InputError, Multirotor, quadrotor_quat, state};

/// Largest `| |q| - 1 |` of the attitude quaternion after a step of
/// [`rk4_step_quaternion`], as measured with an `f64` norm: the rounding of
/// the norm and of the four divisions by it, a few ulp of 1.
pub const QUATERNION_NORM_BOUND: f64 = 4.0 * f64::EPSILON;

/// One classical RK4 step of `dx/dt = f(x)` over `dt`; `f` may refuse a stage.
fn rk4<const N: usize, E>(
    f: impl Fn(&[f64; N]) -> Result<[f64; N], E>,
    x: &[f64; N],
    dt: f64,
) -> Result<[f64; N], E> {
    let add = |k: &[f64; N], h: f64| -> [f64; N] { core::array::from_fn(|i| x[i] + h * k[i]) };
    let k1 = f(x)?;
    let k2 = f(&add(&k1, dt / 2.0))?;
    let k3 = f(&add(&k2, dt / 2.0))?;
    let k4 = f(&add(&k3, dt))?;
    Ok(core::array::from_fn(|i| {
        x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    }))
}

/// One classical Runge-Kutta (RK4) step of `dx/dt = f(x, u)` over `dt` with the
/// input `u` held constant (zero-order hold), on the generated `f` of an
/// Euler-angle model (`quadrotor`, `quad_x`, `hex_x`, ...).
///
/// Every stage goes through the model's check ([`Multirotor::check`]), so a
/// state that has become non-finite, reached gimbal lock (`cos(theta) = 0`)
/// or an input with a negative rotor speed is an error, not a NaN that
/// spreads.
pub fn rk4_step<M: Multirotor<{ state::LEN }, NU>, const NU: usize>(
    model: &M,
    x: &[f64; state::LEN],
    u: &[f64; NU],
    dt: f64,
) -> Result<[f64; state::LEN], InputError> {
    let next = rk4(
        |z| {
            M::check(z, u)?;
            Ok(model.dynamics(z, u))
        },
        x,
        dt,
    )?;
    M::check(&next, u)?;
    Ok(next)
}

/// One RK4 step of a quaternion model (`quadrotor_quat`, `quad_x_quat`, ...), then the
/// quaternion divided by its norm (renormalised), so that
/// `| |q| - 1 | <= QUATERNION_NORM_BOUND` after every step.
///
/// The kinematics keep `|q|` in exact arithmetic, RK4 does not: without the
/// division the norm drifts by the method's error every step (and by the
/// rounding of every step), unbounded over a long run, until the checked API
/// ([`drone_dynamics::QUATERNION_NORM_TOLERANCE`], `1e-6`) refuses the state;
/// with it, the norm stays at rounding level. `x` and the result go through
/// the model's check; the four stages are evaluated unchecked, because
/// inside a step the quaternion leaves the unit sphere by about
/// `(dt |omega|)^2 / 8`, more than that tolerance at flip rates.
pub fn rk4_step_quaternion<M: Multirotor<{ quadrotor_quat::state::LEN }, NU>, const NU: usize>(
    model: &M,
    x: &[f64; quadrotor_quat::state::LEN],
    u: &[f64; NU],
    dt: f64,
) -> Result<[f64; quadrotor_quat::state::LEN], InputError> {
    use quadrotor_quat::state::{Q_W, Q_Z};
    M::check(x, u)?;
    let mut next = rk4(|z| Ok::<_, InputError>(model.dynamics(z, u)), x, dt)?;
    let q = &mut next[Q_W..=Q_Z];
    // a non-finite or zero norm leaves a non-finite state for the check below
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.iter_mut().for_each(|v| *v /= norm);
    M::check(&next, u)?;
    Ok(next)
}
