//! `dronegen trim [MODEL]`: a rotor-speed model's hover trim, or a
//! steady-flight trim; a quaternion model is trimmed on its Euler-angle twin
//! and its state converted.

use crate::error::CliError;
use crate::input::{NUMBER, VELOCITY};
use crate::output::{ensure_finite, print_json};
use crate::params_source::{ParamArgs, load_model};
use drone_dynamics::{Model, Multirotor, TypeVisitor, state};
use dronegen_control::{SteadyFlight, TrimOptions, hover_trim, steady_trim};
use dronegen_sim::FlightState;
use serde_json::json;
use std::io::Write;

/// The flags of `dronegen trim`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A rotor-speed model (see `dronegen models`); default `quadrotor`.
    pub model: Option<String>,
    /// Steady vertical flight at this down velocity, m/s (negative climbs).
    #[arg(
        long,
        value_name = "M_PER_S",
        allow_hyphen_values = true,
        conflicts_with = "velocity",
        value_parser = NUMBER
    )]
    pub w: Option<f64>,
    /// Steady rectilinear flight at this NED velocity, m/s.
    #[arg(long, value_name = "VN,VE,VD", allow_hyphen_values = true, value_parser = VELOCITY)]
    pub velocity: Option<[f64; 3]>,
    /// Heading for --w / --velocity, rad.
    #[arg(long, value_name = "RAD", allow_hyphen_values = true, value_parser = NUMBER)]
    pub yaw: Option<f64>,
    #[command(flatten)]
    pub params: ParamArgs,
}

impl Args {
    /// The steady flight asked for: `None` (hover) without `--w`,
    /// `--velocity` or `--yaw`.
    fn flight(&self) -> Option<SteadyFlight> {
        let velocity_ned = match (self.w, self.velocity) {
            (Some(w), _) => Some([0.0, 0.0, w]),
            (None, velocity) => velocity,
        };
        match (velocity_ned, self.yaw) {
            (None, None) => None,
            (v, yaw) => Some(SteadyFlight {
                velocity_ned: v.unwrap_or([0.0; 3]),
                yaw: yaw.unwrap_or(0.0),
            }),
        }
    }
}

/// The trim of the rotor-speed model `M` (on its Euler-angle twin, the
/// state converted to `M`'s attitude): hover (least-norm squared speeds)
/// without a flight condition, Newton with.
struct Trim<'a> {
    flight: Option<SteadyFlight>,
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
        trim::<M::Euler, NU>(M::ATTITUDE, self.flight, self.params, self.out)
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
    flight: Option<SteadyFlight>,
    params: &ParamArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let design = load_model::<E>(params)?;
    let trim = match flight {
        None => hover_trim(&design)?,
        Some(flight) => steady_trim(&design, &flight, &TrimOptions::default())?,
    };
    let x = in_attitude(attitude, &trim.x);
    ensure_finite("trim", "x", &x)?;
    ensure_finite("trim", "u", &trim.u)?;
    print_json(out, &[("x", json!(x)), ("u", json!(trim.u.as_slice()))])
}

/// Runs the subcommand.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let model = args.model.as_deref().unwrap_or("quadrotor");
    let trim = Trim {
        flight: args.flight(),
        params: &args.params,
        out,
    };
    drone_dynamics::visit_model_type(model, trim)
        .ok_or_else(|| CliError::UnknownModel(model.to_string()))?
}
