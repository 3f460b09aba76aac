//! `dronegen linearize MODEL [--velocity VN,VE,VD | --climb RATE] [--yaw RAD]
//! [--dt DT] [--json]`: `A`, `B` at a trim point, and with `--dt` the discrete
//! `Ad`, `Bd` as well.
//!
//! The trim point: hover in closed form by default; with `--velocity`,
//! `--climb` or `--yaw`, the Newton trim of `dronegen_control::steady_trim`
//! (`--climb RATE` is the vertical flight of `climb_trim`,
//! `V^E = [0, 0, -RATE]`). `quadrotor_quat` is trimmed on the Euler-angle
//! model of the same airframe and its state converted with the generated
//! `euler_to_quaternion`; `rigid_body` has no trim solver and is linearized
//! at rest.
//!
//! The discrete forms are built in [`discrete_forms`], one [`Discrete`] each:
//! today the zero-order hold of the continuous `(A, B)`.

use crate::error::CliError;
use crate::input::{parse_number, parse_vector};
use crate::output::{ensure_finite, print_json, row_major};
use crate::params_source::ParamArgs;
use crate::params_source::{build_model, load};
use crate::table::{format_number, matrix_table};
use drone_dynamics::nalgebra::SMatrix;
use drone_dynamics::{
    InputError, Model, ModelInfo, ModelType, Multirotor, Num, NumList, TypeVisitor, state,
};
use dronegen_control::{SteadyFlight, Trim, TrimOptions, discretize_zoh, hover_trim, steady_trim};
use serde_json::json;
use std::io::Write;

/// The subcommand's options, as typed.
pub struct Options<'a> {
    /// Model name.
    pub model: &'a str,
    /// `--velocity VN,VE,VD`, m/s (NED).
    pub velocity: Option<&'a str>,
    /// `--climb RATE`, m/s (positive up).
    pub climb: Option<&'a str>,
    /// `--yaw RAD`.
    pub yaw: Option<&'a str>,
    /// `--dt DT`, s.
    pub dt: Option<&'a str>,
    /// JSON instead of tables.
    pub json: bool,
}

/// A trim point: the condition (`hover`, `steady` or `rest`, with the
/// flight velocity and heading), `x`, `u`, and how well the solver met it.
struct TrimPoint {
    condition: &'static str,
    velocity_ned: [f64; 3],
    yaw: f64,
    x: Vec<f64>,
    u: Vec<f64>,
    iterations: usize,
    residual: f64,
    description: String,
}

/// One discrete-time model `dx[k+1] = Ad dx[k] + Bd du[k]` about the trim:
/// its JSON keys and table titles, matrices flat, column-major.
struct Discrete {
    a_key: &'static str,
    b_key: &'static str,
    a_title: String,
    b_title: String,
    a: Vec<f64>,
    b: Vec<f64>,
}

/// The trim point with its continuous Jacobians (flat, column-major) and
/// the discrete forms asked for.
struct Linearization {
    trim: TrimPoint,
    state_labels: Vec<&'static str>,
    input_labels: Vec<&'static str>,
    a: Vec<f64>,
    b: Vec<f64>,
    discrete: Vec<Discrete>,
}

fn input_error(source: InputError) -> CliError {
    CliError::Input {
        command: "linearize",
        source,
    }
}

/// The zero-order hold of `(A, B)` (flat, column-major) over `dt`.
fn zoh<const N: usize, const M: usize>(
    a: &[f64],
    b: &[f64],
    dt: f64,
) -> Result<Discrete, CliError> {
    let (ad, bd) = discretize_zoh(
        &SMatrix::<f64, N, N>::from_column_slice(a),
        &SMatrix::<f64, N, M>::from_column_slice(b),
        dt,
    )
    .map_err(|e| CliError::BadValue {
        origin: "--dt".to_string(),
        message: e.to_string(),
    })?;
    let dt = format_number(dt);
    Ok(Discrete {
        a_key: "Ad",
        b_key: "Bd",
        a_title: format!("Ad = e^(A dt), zero-order hold, dt = {dt} s"),
        b_title: format!("Bd = int_0^dt e^(A s) ds B, zero-order hold, dt = {dt} s"),
        a: ad.as_slice().to_vec(),
        b: bd.as_slice().to_vec(),
    })
}

/// The discrete forms of an `N`-state, `M`-input model at `dt` (none without
/// `--dt`): the zero-order hold of the continuous `(A, B)`, and the exact
/// Jacobians `F = d x_next/dx`, `G = d x_next/du` of one RK4 step from the
/// trim, which `step` computes (flat, column-major) with the model's own
/// `checked_step_and_jacobians`.
fn discrete_forms<const N: usize, const M: usize>(
    a: &[f64],
    b: &[f64],
    dt: Option<f64>,
    step: impl FnOnce(f64) -> Result<(Vec<f64>, Vec<f64>), CliError>,
) -> Result<Vec<Discrete>, CliError> {
    let Some(dt) = dt else {
        return Ok(Vec::new());
    };
    let zoh = zoh::<N, M>(a, b, dt)?;
    let (f, g) = step(dt)?;
    let dt = format_number(dt);
    Ok(vec![
        zoh,
        Discrete {
            a_key: "F",
            b_key: "G",
            a_title: format!("F = d x_next / dx, one RK4 step, dt = {dt} s"),
            b_title: format!("G = d x_next / du, one RK4 step, dt = {dt} s"),
            a: f,
            b: g,
        },
    ])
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

/// The steady flight of the flags (`None`: hover); a model without rotors
/// (`rigid_body`) takes none.
fn flight(info: &ModelInfo, options: &Options<'_>) -> Result<Option<SteadyFlight>, CliError> {
    let velocity = match (options.velocity, options.climb) {
        (Some(v), _) => Some(parse_vector(
            "--velocity",
            v,
            "the NED velocity",
            &["v_n", "v_e", "v_d"],
        )?),
        (None, Some(rate)) => Some([0.0, 0.0, -parse_number("--climb", rate)?]),
        (None, None) => None,
    };
    let yaw = options.yaw.map(|y| parse_number("--yaw", y)).transpose()?;
    if info.model_type != ModelType::Multirotor {
        let flag = [
            ("--velocity", options.velocity),
            ("--climb", options.climb),
            ("--yaw", options.yaw),
        ]
        .into_iter()
        .find_map(|(flag, value)| value.map(|_| flag));
        if let Some(flag) = flag {
            return Err(CliError::BadValue {
                origin: flag.to_string(),
                message: format!(
                    "{} has no trim solver and is linearized at rest; flight conditions are for quadrotor and quadrotor_quat",
                    info.name
                ),
            });
        }
        return Ok(None);
    }
    Ok(match (velocity, yaw) {
        (None, None) => None,
        (velocity, yaw) => Some(SteadyFlight {
            velocity_ned: velocity.unwrap_or([0.0; 3]),
            yaw: yaw.unwrap_or(0.0),
        }),
    })
}

/// `--dt`: a positive, finite sample time.
fn sample_time(dt: Option<&str>) -> Result<Option<f64>, CliError> {
    let Some(text) = dt else {
        return Ok(None);
    };
    let dt = parse_number("--dt", text)?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(CliError::BadValue {
            origin: "--dt".to_string(),
            message: format!(
                "the sample time must be positive and finite, got {} s",
                Num(dt)
            ),
        });
    }
    Ok(Some(dt))
}

/// The `trim` object of the JSON output.
fn trim_json(trim: &TrimPoint) -> serde_json::Value {
    json!({
        "condition": trim.condition,
        "velocity_ned": trim.velocity_ned,
        "yaw": trim.yaw,
        "iterations": trim.iterations,
        "residual": trim.residual,
    })
}

/// Runs the subcommand.
pub fn run(options: &Options<'_>, params: &ParamArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let info = crate::evaluation::info(options.model)?;
    let dt = sample_time(options.dt)?;
    let flight = flight(&info, options)?;
    let lin = drone_dynamics::visit_model_type(options.model, Linearize { flight, dt, params })
        .ok_or_else(|| CliError::UnknownModel(options.model.to_string()))??;
    ensure_finite("linearize", "A (column-major)", &lin.a)?;
    ensure_finite("linearize", "B (column-major)", &lin.b)?;
    for d in &lin.discrete {
        ensure_finite("linearize", &format!("{} (column-major)", d.a_key), &d.a)?;
        ensure_finite("linearize", &format!("{} (column-major)", d.b_key), &d.b)?;
    }
    let (nx, nu) = (lin.state_labels.len(), lin.input_labels.len());
    if options.json {
        let mut fields = vec![
            ("model", json!(info.name)),
            ("trim", trim_json(&lin.trim)),
            ("x", json!(lin.trim.x)),
            ("u", json!(lin.trim.u)),
            ("A", json!(row_major(&lin.a, nx, nx))),
            ("B", json!(row_major(&lin.b, nx, nu))),
        ];
        if let Some(dt) = dt {
            fields.push(("dt", json!(dt)));
        }
        for d in &lin.discrete {
            fields.push((d.a_key, json!(row_major(&d.a, nx, nx))));
            fields.push((d.b_key, json!(row_major(&d.b, nx, nu))));
        }
        return print_json(out, &fields);
    }
    let rows: Vec<String> = lin
        .state_labels
        .iter()
        .map(|l| format!("{l}_dot"))
        .collect();
    let mut text = format!(
        "{}\n\nA = d(xdot)/dx\n{}\nB = d(xdot)/du\n{}",
        lin.trim.description,
        matrix_table(&rows, &lin.state_labels, &row_major(&lin.a, nx, nx)),
        matrix_table(&rows, &lin.input_labels, &row_major(&lin.b, nx, nu)),
    );
    let next: Vec<String> = lin.state_labels.iter().map(|l| format!("{l}+")).collect();
    for d in &lin.discrete {
        text.push_str(&format!(
            "\n{}\n{}\n{}\n{}",
            d.a_title,
            matrix_table(&next, &lin.state_labels, &row_major(&d.a, nx, nx)),
            d.b_title,
            matrix_table(&next, &lin.input_labels, &row_major(&d.b, nx, nu)),
        ));
    }
    out.write_all(text.as_bytes()).map_err(CliError::Stdout)
}
