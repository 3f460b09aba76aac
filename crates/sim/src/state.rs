//! The state layouts the simulator flies: the Euler-angle state of `quadrotor`
//! (12) and the quaternion state of `quadrotor_quat` (13).
//!
//! Both start with the position `[p_n, p_e, p_d]`; the scenarios, the
//! built-in controllers and the plot speak Euler angles, so each layout
//! converts to and from the 12-state with the generated
//! [`euler_to_quaternion`] and [`quaternion_to_euler`].

use drone_dynamics::{euler_to_quaternion, quadrotor_quat, quaternion_to_euler, state};

/// A state vector the simulator knows the layout of: `[f64; 12]` (Euler
/// angles, [`drone_dynamics::state`]) or `[f64; 13]` (unit quaternion,
/// [`quadrotor_quat::state`]).
pub trait FlightState: Copy {
    /// The state labels, in order (the CSV's state columns).
    const LABELS: &'static [&'static str];
    /// `true` when the attitude is Euler angles, whose kinematics are singular
    /// at `theta = +-90 deg` (gimbal lock).
    const GIMBAL_LOCK: bool;
    /// The same physical state from the Euler-angle 12-state: position, body
    /// velocity and rates as they are, the attitude converted.
    fn from_euler_state(x: &[f64; state::LEN]) -> Self;
    /// The Euler-angle 12-state of this state (the inverse of
    /// [`FlightState::from_euler_state`] up to the angle ranges of
    /// [`quaternion_to_euler`]).
    fn to_euler_state(&self) -> [f64; state::LEN];
}

impl FlightState for [f64; state::LEN] {
    const LABELS: &'static [&'static str] = &state::LABELS;
    const GIMBAL_LOCK: bool = true;

    fn from_euler_state(x: &[f64; state::LEN]) -> Self {
        *x
    }

    fn to_euler_state(&self) -> [f64; state::LEN] {
        *self
    }
}

impl FlightState for [f64; quadrotor_quat::state::LEN] {
    const LABELS: &'static [&'static str] = &quadrotor_quat::state::LABELS;
    const GIMBAL_LOCK: bool = false;

    fn from_euler_state(x: &[f64; state::LEN]) -> Self {
        use quadrotor_quat::state as q;
        let mut xq = [0.0; q::LEN];
        xq[q::P_N..=q::P_D].copy_from_slice(&x[state::P_N..=state::P_D]);
        xq[q::Q_W..=q::Q_Z].copy_from_slice(&euler_to_quaternion(&[
            x[state::PHI],
            x[state::THETA],
            x[state::PSI],
        ]));
        xq[q::U..=q::R].copy_from_slice(&x[state::U..=state::R]);
        xq
    }

    fn to_euler_state(&self) -> [f64; state::LEN] {
        use quadrotor_quat::state as q;
        let mut x = [0.0; state::LEN];
        x[state::P_N..=state::P_D].copy_from_slice(&self[q::P_N..=q::P_D]);
        let quaternion = [self[q::Q_W], self[q::Q_X], self[q::Q_Y], self[q::Q_Z]];
        x[state::PHI..=state::PSI].copy_from_slice(&quaternion_to_euler(&quaternion));
        x[state::U..=state::R].copy_from_slice(&self[q::U..=q::R]);
        x
    }
}

/// The pitch of the vehicle measured through a flip, rad:
/// `atan2(sin(theta), cos(phi) cos(theta))`, the angle from earth-down to the
/// body z axis seen along the pitch axis (`atan2(-R31, R33)` of `R_b^E`).
///
/// It is `theta` at zero roll, and, unlike `theta` (confined to
/// `[-90, 90] deg`, with roll and yaw jumping by 180 deg where a flip passes
/// 90 deg), continuous through the vertical: a backflip reads 180 deg upside
/// down. [`unwrapped_pitch`] follows it over a run.
#[must_use]
pub fn flip_pitch(x: &[f64; state::LEN]) -> f64 {
    let (phi, theta) = (x[state::PHI], x[state::THETA]);
    theta.sin().atan2(phi.cos() * theta.cos())
}

/// [`flip_pitch`] along a sequence of states, unwrapped (each step taken
/// within `(-pi, pi]`), so a full flip ends near `2 pi`. The samples must be
/// dense enough that the pitch moves less than `pi` between two of them.
#[must_use]
pub fn unwrapped_pitch<S: FlightState>(states: impl IntoIterator<Item = S>) -> Vec<f64> {
    use core::f64::consts::PI;
    let mut out: Vec<f64> = Vec::new();
    for s in states {
        let pitch = flip_pitch(&s.to_euler_state());
        let next = match out.last() {
            Some(&last) => {
                let mut step = (pitch - last).rem_euclid(2.0 * PI);
                if step > PI {
                    step -= 2.0 * PI;
                }
                last + step
            }
            None => pitch,
        };
        out.push(next);
    }
    out
}
