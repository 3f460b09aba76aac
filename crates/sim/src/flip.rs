//! The `flip` scenario's controller: a scripted backflip about the pitch axis,
//! with the hover LQR before and after.
//!
//! From hover at the origin:
//!
//! 1. hover (LQR) until `t = 0.5 s`;
//! 2. boost: every rotor at `sqrt(2) n_h` (twice the hover thrust) for 0.3 s,
//!    so that the vehicle climbs into the flip;
//! 3. pitch up: the front rotors at `n_h + dn`, the rear ones at `n_h - dn`
//!    for `T = 0.3 s`: a constant pitch acceleration `alpha`;
//! 4. pitch down: the differential reversed for another `T`, which stops the
//!    rotation after `alpha T^2 = 2 pi`, one full turn;
//! 5. recovery: the hover LQR brings the vehicle back to the reference.
//!
//! The front and rear rotors are those whose speed pitches the vehicle at
//! hover: the sign of their column of the generated `B` in the `q` row (the
//! sign of `x_i`; a rotor on the pitch axis, as hexa-X's motors 1 and 2, is
//! neither and keeps the mean speed). For the symmetric layouts shipped,
//! `+-dn` about a common speed gives a pitch moment exactly linear in `dn`
//! (the `n^2` terms cancel) and no roll or yaw moment (the yaw torques and
//! the rotor momenta cancel in pairs), so `alpha = dn * b` with
//! `b = sum_i side_i B[q, i]`, from the `B` at hover that the LQR was
//! designed with. The phase lengths are whole controller periods, so the
//! turn is `2 pi` up to the inflow dependence of the thrust (`CT1`, `CQ1`,
//! zero by default) at any controller rate. A rotor speed the script would
//! take below zero (an airframe too heavy to turn in `T`) is clamped to zero.
//!
//! The vehicle passes `theta = 90 deg` on the way up and is upside down half
//! way: only a quaternion model (`quadrotor_quat`, `quad_x_quat`, ...) can fly
//! this.

use crate::controller::Controller;
use core::f64::consts::PI;
use drone_dynamics::{quadrotor_quat, state};
use dronegen_control::{HoverLqr, HoverReference};

/// Hover time before the flip, s.
pub const FLIP_START: f64 = 0.5;
/// Length of the boost, s.
pub const FLIP_BOOST: f64 = 0.3;
/// Thrust of the boost, in units of the hover thrust.
pub const FLIP_BOOST_THRUST: f64 = 2.0;
/// Length of each half of the rotation (accelerate, then stop), s.
pub const FLIP_HALF: f64 = 0.3;

/// The flip's timing and rotor speeds, derived from the hover LQR's design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlipSchedule {
    /// Controller rate, Hz: the phase boundaries are whole periods.
    pub rate: f64,
    /// The boost starts, s.
    pub start: f64,
    /// The boost ends and the pitch-up begins, s.
    pub pitch_up: f64,
    /// The differential reverses, s.
    pub pitch_down: f64,
    /// The rotation is over and the LQR takes back over, s.
    pub end: f64,
    /// Rotor speed of the boost (of rotor 1; each rotor at `sqrt(2)` times
    /// its hover speed), rev/s.
    pub boost_speed: f64,
    /// Mean rotor speed while turning (the hover speed of rotor 1; each
    /// rotor turns about its own), rev/s.
    pub mean_speed: f64,
    /// Differential `dn` added at the front rotors and taken at the rear
    /// ones while pitching up (the reverse while stopping), rev/s.
    pub differential: f64,
    /// Pitch acceleration while pitching up, rad/s^2.
    pub pitch_acceleration: f64,
}

/// Each rotor's side: `+1` front, `-1` rear, `0` on the pitch axis, the sign
/// of its pitch acceleration at hover (`B[q, i]`), zero below `1e-9` of the
/// largest.
fn front_minus_rear<const NU: usize>(lqr: &HoverLqr<NU>) -> [f64; NU] {
    let (_, b) = lqr.linearization();
    let largest = (0..NU).fold(0.0_f64, |m, i| m.max(b[(state::Q, i)].abs()));
    core::array::from_fn(|i| {
        let pitch = b[(state::Q, i)];
        if pitch.abs() <= 1e-9 * largest {
            0.0
        } else {
            pitch.signum()
        }
    })
}

impl FlipSchedule {
    /// The schedule for the airframe and rate of `lqr` (see the module docs).
    #[must_use]
    pub fn new<const NU: usize>(lqr: &HoverLqr<NU>) -> Self {
        let rate = lqr.rate();
        // whole controller periods, at least one
        let periods = |s: f64| (s * rate).round().max(1.0);
        let start = periods(FLIP_START);
        let pitch_up = start + periods(FLIP_BOOST);
        let half = periods(FLIP_HALF);
        let (pitch_down, end) = (pitch_up + half, pitch_up + 2.0 * half);
        let n_h = lqr.trim().u[0];
        let (_, b) = lqr.linearization();
        let b_pitch: f64 = front_minus_rear(lqr)
            .iter()
            .enumerate()
            .map(|(i, s)| s * b[(state::Q, i)])
            .sum();
        let half_s = half / rate;
        let pitch_acceleration = 2.0 * PI / (half_s * half_s);
        Self {
            rate,
            start: start / rate,
            pitch_up: pitch_up / rate,
            pitch_down: pitch_down / rate,
            end: end / rate,
            boost_speed: n_h * FLIP_BOOST_THRUST.sqrt(),
            mean_speed: n_h,
            differential: pitch_acceleration / b_pitch,
            pitch_acceleration,
        }
    }
}

/// The flip controller of the `flip` scenario, on the quaternion state of a
/// vehicle with `NU` rotors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlipManeuver<const NU: usize = 4> {
    lqr: HoverLqr<NU>,
    schedule: FlipSchedule,
    side: [f64; NU],
}

/// Where in the flip a time falls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Hover,
    Boost,
    PitchUp,
    PitchDown,
}

impl<const NU: usize> FlipManeuver<NU> {
    /// The flip flown around `lqr` (hover before, recovery after), at its rate.
    #[must_use]
    pub fn new(lqr: HoverLqr<NU>) -> Self {
        let schedule = FlipSchedule::new(&lqr);
        let side = front_minus_rear(&lqr);
        Self {
            lqr,
            schedule,
            side,
        }
    }

    /// The timing and rotor speeds.
    #[must_use]
    pub fn schedule(&self) -> &FlipSchedule {
        &self.schedule
    }

    fn phase(&self, t: f64) -> Phase {
        let s = &self.schedule;
        // compare whole controller periods: `t` is a multiple of the period
        // up to rounding, so the boundaries fall exactly between two calls
        let tick = (t * s.rate).round();
        let at = |boundary: f64| (boundary * s.rate).round();
        if tick < at(s.start) || tick >= at(s.end) {
            Phase::Hover
        } else if tick < at(s.pitch_up) {
            Phase::Boost
        } else if tick < at(s.pitch_down) {
            Phase::PitchUp
        } else {
            Phase::PitchDown
        }
    }
}

impl<const NU: usize> Controller<{ quadrotor_quat::state::LEN }, NU> for FlipManeuver<NU> {
    fn command(
        &mut self,
        t: f64,
        x: &[f64; quadrotor_quat::state::LEN],
        reference: &HoverReference,
    ) -> [f64; NU] {
        let s = &self.schedule;
        // about each rotor's hover speed (all alike on the layouts shipped)
        let hover = self.lqr.trim().u;
        let differential = |sign: f64| -> [f64; NU] {
            core::array::from_fn(|i| (hover[i] + sign * self.side[i] * s.differential).max(0.0))
        };
        match self.phase(t) {
            Phase::Hover => Controller::command(&mut self.lqr, t, x, reference),
            Phase::Boost => hover.map(|n| n * FLIP_BOOST_THRUST.sqrt()),
            Phase::PitchUp => differential(1.0),
            Phase::PitchDown => differential(-1.0),
        }
    }

    fn design_rate(&self) -> Option<f64> {
        Some(self.schedule.rate)
    }
}
