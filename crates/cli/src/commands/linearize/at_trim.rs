//! The linearization of a model at its trim point: a rotor-speed model at
//! the hover or steady-flight trim of its Euler-angle twin, a force-and-moment
//! model at rest; with a sample time, the discrete forms as well.

use super::discrete::{Discrete, discrete_forms};
use crate::error::CliError;
use crate::params_source::{ParamArgs, build_model, load};
use crate::table::format_number;
use drone_dynamics::{InputError, Model, Multirotor, Num, NumList, TypeVisitor, state};
use dronegen_control::{SteadyFlight, Trim, TrimOptions, hover_trim, steady_trim};

/// A trim point: the condition (`hover`, `steady` or `rest`, with the
/// flight velocity and heading), `x`, `u`, and how well the solver met it.
pub struct TrimPoint {
    pub condition: &'static str,
    pub velocity_ned: [f64; 3],
    pub yaw: f64,
    pub x: Vec<f64>,
    pub u: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
    pub description: String,
}

/// The trim point with its continuous Jacobians (flat, column-major) and
/// the discrete forms asked for.
pub struct Linearization {
    pub trim: TrimPoint,
    pub state_labels: Vec<&'static str>,
    pub input_labels: Vec<&'static str>,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub discrete: Vec<Discrete>,
}

fn input_error(source: InputError) -> CliError {
    CliError::Input {
        command: "linearize",
        source,
    }
}

/// The trim point of `flight` (hover without one) of the Euler-angle twin
/// `design` of `M`, with `x` in `M`'s state.
fn multirotor_trim<M: Multirotor<NX, NU>, const NX: usize, const NU: usize>(
    design: &M::Euler,
    flight: Option<SteadyFlight>,
) -> Result<(Trim<NU>, TrimPoint), CliError> {
    let name = M::NAME;
    let trim = match flight {
        Some(flight) => steady_trim(design, &flight, &TrimOptions::default())?,
        None => hover_trim(design)?,
    };
    let x = M::from_euler_state(&trim.x).to_vec();
    let description = match flight {
        Some(flight) => format!(
            "{} in steady flight at V = {} m/s (NED), psi = {} rad: phi = {} rad, theta = {} rad, rotors [{}] rev/s (Newton: {} iterations, residual {:.1e})",
            name,
            NumList(&flight.velocity_ned),
            Num(flight.yaw),
            format_number(trim.x[state::PHI]),
            format_number(trim.x[state::THETA]),
            trim.u.map(format_number).join(", "),
            trim.iterations,
            trim.residual,
        ),
        None if trim.u.iter().all(|&n| n == trim.u[0]) => format!(
            "{} at hover: level, at rest, psi = 0, every rotor at n_h = {} rev/s",
            name,
            format_number(trim.u[0])
        ),
        None => format!(
            "{} at hover: level, at rest, psi = 0, rotors [{}] rev/s (least-norm squared speeds)",
            name,
            trim.u.map(format_number).join(", ")
        ),
    };
    let point = TrimPoint {
        condition: if flight.is_some() { "steady" } else { "hover" },
        velocity_ned: flight.map_or([0.0; 3], |f| f.velocity_ned),
        yaw: flight.map_or(0.0, |f| f.yaw),
        x,
        u: trim.u.to_vec(),
        iterations: trim.iterations,
        residual: trim.residual,
        description,
    };
    Ok((trim, point))
}

/// The linearization of the rotor-speed model `M` at the trim of its
/// Euler-angle twin (the same airframe, validated once for both).
fn multirotor<M: Multirotor<NX, NU>, const NX: usize, const NU: usize>(
    flight: Option<SteadyFlight>,
    dt: Option<f64>,
    params: &ParamArgs,
) -> Result<Linearization, CliError> {
    let airframe = load::<M::Params>(params)?;
    let design = build_model::<M::Euler>(airframe)?;
    let vehicle = build_model::<M>(airframe)?;
    let (trim, point) = multirotor_trim::<M, NX, NU>(&design, flight)?;
    let x = M::from_euler_state(&trim.x);
    M::check(&x, &trim.u).map_err(input_error)?;
    let (_, a, b) = vehicle.linearize(&x, &trim.u);
    let (a, b) = (a.as_slice().to_vec(), b.as_slice().to_vec());
    let discrete = discrete_forms::<NX, NU>(&a, &b, dt, |dt| {
        let (_, f, g) = vehicle
            .checked_step_and_jacobians(&x, &trim.u, dt)
            .map_err(input_error)?;
        Ok((f.as_ref().to_vec(), g.as_ref().to_vec()))
    })?;
    Ok(Linearization {
        trim: point,
        state_labels: M::STATE_LABELS.to_vec(),
        input_labels: M::ROTOR_LABELS.to_vec(),
        discrete,
        a,
        b,
    })
}

/// The linearization of a model type: a rotor-speed model at its trim,
/// the rigid body at rest.
struct Linearize<'a> {
    flight: Option<SteadyFlight>,
    dt: Option<f64>,
    params: &'a ParamArgs,
}

impl TypeVisitor for Linearize<'_> {
    type Output = Result<Linearization, CliError>;
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
    ) -> Self::Output {
        multirotor::<M, NX, NU>(self.flight, self.dt, self.params)
    }
    fn visit<M: Model>(self) -> Self::Output {
        at_rest::<M>(self.dt, self.params)
    }
}

/// A force-and-moment model at rest: level, the input the weight's
/// opposite along body z (`u = [0, 0, -m g, 0, 0, 0]`).
fn at_rest<M: Model>(dt: Option<f64>, params: &ParamArgs) -> Result<Linearization, CliError> {
    use drone_dynamics::ParameterSet as _;
    let body = build_model::<M>(load::<M::Params>(params)?)?;
    let p = body.params();
    let weight = p.get("m").unwrap_or(f64::NAN) * p.get("g").unwrap_or(f64::NAN);
    let x = M::REST;
    let mut u = <M::Input as drone_dynamics::Array>::ZERO;
    // the wrench input's third entry is the body z force (docs/model.md model `rigid_body`)
    u.as_mut()[2] = -weight;
    let (xdot, a, b) = body
        .checked_dynamics_and_jacobians(&x, &u)
        .map_err(input_error)?;
    let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
    let (a, b) = (a.as_ref().to_vec(), b.as_ref().to_vec());
    let discrete = match dt {
        None => Vec::new(),
        Some(_) if (nx, nu) == (state::LEN, 6) => {
            discrete_forms::<{ state::LEN }, 6>(&a, &b, dt, |dt| {
                let (_, f, g) = body
                    .checked_step_and_jacobians(&x, &u, dt)
                    .map_err(input_error)?;
                Ok((f.as_ref().to_vec(), g.as_ref().to_vec()))
            })?
        }
        Some(_) => {
            return Err(CliError::UnsupportedModel {
                command: "linearize --dt",
                model: M::NAME,
                supported: "models of 12 states and 6 inputs at rest, and the rotor-speed models",
            });
        }
    };
    Ok(Linearization {
        trim: TrimPoint {
            condition: "rest",
            velocity_ned: [0.0; 3],
            yaw: 0.0,
            x: x.as_ref().to_vec(),
            u: u.as_ref().to_vec(),
            iterations: 0,
            residual: xdot.as_ref()[state::U..]
                .iter()
                .fold(0.0, |worst: f64, v| worst.max(v.abs())),
            description: format!(
                "{} at rest: level, psi = 0, u = [0, 0, -m g, 0, 0, 0] with -m g = {} N",
                M::NAME,
                format_number(-weight)
            ),
        },
        state_labels: M::STATE_LABELS.to_vec(),
        input_labels: M::INPUT_LABELS.to_vec(),
        discrete,
        a,
        b,
    })
}

/// The linearization of the model called `name` at its trim point (`flight`,
/// or hover), with the discrete forms of sample time `dt`.
pub fn linearize(
    name: &str,
    flight: Option<SteadyFlight>,
    dt: Option<f64>,
    params: &ParamArgs,
) -> Result<Linearization, CliError> {
    drone_dynamics::visit_model_type(name, Linearize { flight, dt, params })
        .ok_or_else(|| CliError::UnknownModel(name.to_string()))?
}
