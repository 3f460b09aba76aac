//! `dronegen trim [MODEL]`: a rotor-speed model's hover trim, or a
//! steady-flight trim; a quaternion model is trimmed on its Euler-angle twin
//! and its state converted.

use crate::error::CliError;
use crate::input::{parse_number, parse_vector};
use crate::output::{ensure_finite, print_json};
use crate::params_source::ParamArgs;
use crate::params_source::load_model;
use drone_dynamics::{Model, Multirotor, TypeVisitor, state};
use dronegen_control::{SteadyFlight, TrimOptions, hover_trim, steady_trim};
use dronegen_sim::FlightState;
use serde_json::json;
use std::io::Write;

/// The trim of the rotor-speed model `M` (on its Euler-angle twin, the
/// state converted to `M`'s attitude): hover (least-norm squared speeds)
/// without `w`/`velocity`/`yaw`, Newton with.
struct Trim<'a> {
    flags: (Option<&'a str>, Option<&'a str>, Option<&'a str>),
    params: &'a ParamArgs,
    out: &'a mut dyn Write,
}

impl TypeVisitor for Trim<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model>(self) -> Self::Output {
        Err(CliError::UnsupportedModel {
            command: "trim",
            model: M::NAME,
            supported: "the rotor-speed models (every model but rigid_body)",
        })
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
    ) -> Self::Output {
        let (w, velocity, yaw) = self.flags;
        trim::<M::Euler, NU>(M::ATTITUDE, w, velocity, yaw, self.params, self.out)
    }
}

/// The state of level flight `x` (Euler angles) in the attitude `attitude`.
pub fn in_attitude(attitude: drone_dynamics::Attitude, x: &[f64; state::LEN]) -> Vec<f64> {
    match attitude {
        drone_dynamics::Attitude::Euler => x.to_vec(),
        drone_dynamics::Attitude::Quaternion => <[f64; 13]>::from_euler_state(x).to_vec(),
    }
}

fn trim<E: Multirotor<{ state::LEN }, NU>, const NU: usize>(
    attitude: drone_dynamics::Attitude,
    w: Option<&str>,
    velocity: Option<&str>,
    yaw: Option<&str>,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let design = load_model::<E>(params)?;
    let velocity_ned = match (w, velocity) {
        (Some(w), _) => Some([0.0, 0.0, parse_number("--w", w)?]),
        (None, Some(v)) => Some(parse_vector(
            "--velocity",
            v,
            "the NED velocity",
            &["v_n", "v_e", "v_d"],
        )?),
        (None, None) => None,
    };
    let yaw = yaw.map(|y| parse_number("--yaw", y)).transpose()?;
    let trim = match (velocity_ned, yaw) {
        (None, None) => hover_trim(&design)?,
        (v, yaw) => steady_trim(
            &design,
            &SteadyFlight {
                velocity_ned: v.unwrap_or([0.0; 3]),
                yaw: yaw.unwrap_or(0.0),
            },
            &TrimOptions::default(),
        )?,
    };
    let x = in_attitude(attitude, &trim.x);
    ensure_finite("trim", "x", &x)?;
    ensure_finite("trim", "u", &trim.u)?;
    print_json(out, &[("x", json!(x)), ("u", json!(trim.u.as_slice()))])
}

/// Runs the subcommand for `model`.
pub fn run(
    model: &str,
    flags: (Option<&str>, Option<&str>, Option<&str>),
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    drone_dynamics::visit_model_type(model, Trim { flags, params, out })
        .ok_or_else(|| CliError::UnknownModel(model.to_string()))?
}
