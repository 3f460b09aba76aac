//! Trim: inputs and states of steady flight.
//!
//! Hover is linear in the squared rotor speeds: at rest the inflow is zero,
//! so `[m g, 0, 0, 0] = G [n_1^2, ..., n_N^2]` with the generated allocation
//! matrix `G`, and [`hover_trim`] takes its least-norm solution (for the
//! quadrotor the closed form of docs/model.md, `n_h = sqrt(m g / (4 rho D^4
//! CT0))`, [`drone_dynamics::Quadrotor::hover_trim`]). Steady rectilinear
//! flight at another velocity is not linear once the rotor coefficients
//! depend on the inflow (`CT1 != 0`) or the drag acts, so [`steady_trim`]
//! solves it with Newton's method on the generated dynamics and Jacobians:
//!
//! - given: the earth-frame (NED) velocity `V^E` and the yaw `psi`; rates are
//!   zero and the body velocity is `V^b = R_E^b(phi, theta, psi) V^E`, with its
//!   derivatives by roll and pitch from the generated
//!   [`drone_dynamics::blocks::velocity_body()`];
//! - unknowns: roll `phi`, pitch `theta` and the `N` rotor speeds;
//! - equations: `u_dot = v_dot = w_dot = p_dot = q_dot = r_dot = 0`
//!   (the position moves at `V^E`, the angles stay since the rates are zero).
//!
//! The Newton matrix is `J = [A[6..12, {phi, theta}] + A[6..12, 6..9]
//! dV^b/d(phi, theta), B[6..12, :]]` (6 x `2 + N`), from the generated `A`
//! and `B`. With four rotors it is square and the step solves it; with more
//! the step is the least-norm one, `J^T (J J^T)^-1 r`, so that from the
//! hover trim the iteration stays near the least-norm speeds. A vertical
//! climb or descent ([`climb_trim`]) is the case `V^E = [0, 0, w]`.
//!
//! [`Trim`] is [`drone_dynamics::Trim`], the one result type of every trim.

use crate::mixer::{Mixer, MixerError};
use drone_dynamics::{InputError, Multirotor, Num, NumList, blocks, state};
use nalgebra::{DMatrix, DVector, SVector, Vector3};

pub use drone_dynamics::Trim;

/// A steady rectilinear flight condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyFlight {
    /// Velocity over ground in NED, m/s (`[0, 0, -1]` climbs at 1 m/s).
    pub velocity_ned: [f64; 3],
    /// Heading `psi`, rad.
    pub yaw: f64,
}

/// Settings of the Newton trim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrimOptions {
    /// Converged when every velocity and rate derivative is below this (SI).
    pub tolerance: f64,
    /// Give up after this many Newton steps.
    pub max_iterations: usize,
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_iterations: 50,
        }
    }
}

/// Why a trim could not be found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrimError {
    /// A component of the flight condition is NaN or infinite.
    #[error("trim: flight condition {name} is not finite ({})", Num(*.value))]
    InvalidCondition {
        /// Which component.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The tolerance of the [`TrimOptions`] is NaN or negative (a NaN one
    /// would let any residual pass as converged).
    #[error("trim: tolerance must be a non-negative number, got {}", Num(*.tolerance))]
    InvalidTolerance {
        /// The rejected tolerance.
        tolerance: f64,
    },
    /// The Newton iteration did not reach the tolerance.
    #[error(
        "trim: no steady flight at V = {} m/s found: Newton stopped after {iterations} iterations with residual {residual:.3e} (the condition may be beyond the airframe, e.g. |V| >= 1/Kc)",
        NumList(.velocity_ned)
    )]
    NotConverged {
        /// The requested velocity, NED, m/s.
        velocity_ned: [f64; 3],
        /// Iterations run.
        iterations: usize,
        /// Largest velocity or rate derivative left, SI.
        residual: f64,
    },
    /// The Newton matrix became singular.
    #[error("trim: singular Newton matrix at iteration {iteration}")]
    Singular {
        /// The iteration.
        iteration: usize,
    },
    /// The equations are solved only with a negative rotor speed: infeasible.
    #[error(
        "trim: infeasible, steady flight at V = {} m/s needs rotor {label} at {} rev/s < 0",
        NumList(.velocity_ned),
        Num(*.value)
    )]
    NegativeRotorSpeed {
        /// The requested velocity, NED, m/s.
        velocity_ned: [f64; 3],
        /// Zero-based rotor index.
        index: usize,
        /// Rotor label.
        label: &'static str,
        /// The speed found, rev/s.
        value: f64,
    },
    /// The airframe cannot hover level with every rotor turning: its
    /// allocation matrix does not span `[T, L, M, N]`, or the least-norm
    /// squared speeds of `[m g, 0, 0, 0]` have a negative entry.
    #[error("trim: no level hover: {0}")]
    Hover(#[from] MixerError),
    /// The rotors of a table with tilted axes cannot make the level hover
    /// wrench `[0, 0, -m g, 0, 0, 0]` exactly: the least-squares speeds leave
    /// a force or moment of `residual`.
    #[error(
        "trim: no level hover: the rotors cannot make the hover wrench [0, 0, -m g, 0, 0, 0]; the closest squared speeds leave {} N (or N m)",
        Num(*.residual)
    )]
    HoverWrench {
        /// The largest entry of the wrench left, N or N m.
        residual: f64,
    },
    /// An iterate left the domain of the model (gimbal lock, non-finite values).
    #[error("trim: iteration {iteration} left the model's domain: {source}")]
    Domain {
        /// The iteration.
        iteration: usize,
        /// What the model rejected.
        source: InputError,
    },
    /// The dynamics or their Jacobians overflowed to a non-finite value: the
    /// flight condition is far outside the model's range.
    #[error(
        "trim: the dynamics are not finite at iteration {iteration} for V = {} m/s: the condition is outside the model's range",
        NumList(.velocity_ned)
    )]
    NotFinite {
        /// The requested NED velocity, m/s.
        velocity_ned: [f64; 3],
        /// The iteration.
        iteration: usize,
    },
}

/// Steady vertical flight at body (= earth, since level) down velocity `w`,
/// m/s: `w < 0` climbs, `w > 0` descends. See [`steady_trim`].
pub fn climb_trim<M: Multirotor<{ state::LEN }, NU>, const NU: usize>(
    model: &M,
    w: f64,
    options: &TrimOptions,
) -> Result<Trim<NU>, TrimError> {
    steady_trim(
        model,
        &SteadyFlight {
            velocity_ned: [0.0, 0.0, w],
            yaw: 0.0,
        },
        options,
    )
}

/// Level hover at rest at the origin, heading 0, of the Euler-angle model
/// `model`: the least-norm squared speeds `G+ [m g, 0, 0, 0]` of its
/// generated allocation matrix ([`Mixer::rotor_speeds`]). `residual` is
/// measured on the generated dynamics at that point. An airframe that cannot
/// hover with every rotor turning is [`TrimError::Hover`], naming the rotor.
pub fn hover_trim<M: Multirotor<{ state::LEN }, NU>, const NU: usize>(
    model: &M,
) -> Result<Trim<NU>, TrimError> {
    let allocation = model.allocation();
    let u = match Mixer::from_wrench_allocation(&allocation, M::ROTOR_LABELS) {
        Some(mixer) => mixer?.rotor_speeds(model.weight(), [0.0; 3])?,
        None => full_wrench_hover(&allocation, model.weight(), M::ROTOR_LABELS)?,
    };
    let x = M::REST;
    let xdot = model.dynamics(&x, &u);
    let residual = xdot[state::U..]
        .iter()
        .fold(0.0, |worst: f64, v| worst.max(v.abs()));
    Ok(Trim {
        x,
        u,
        iterations: 0,
        residual,
    })
}

/// The least-norm squared speeds of the level hover wrench
/// `[0, 0, -m g, 0, 0, 0]` (force and moment, body axes FRD) of a rotor
/// table with tilted axes, from the full 6 x `NU` allocation matrix (its
/// pseudo-inverse by SVD, rows equilibrated): the rotors must make the
/// wrench exactly (no horizontal force, no moment left) with no negative
/// squared speed.
fn full_wrench_hover<const NU: usize>(
    allocation: &nalgebra::SMatrix<f64, 6, NU>,
    weight: f64,
    labels: [&'static str; NU],
) -> Result<[f64; NU], TrimError> {
    let wrench = nalgebra::Vector6::new(0.0, 0.0, -weight, 0.0, 0.0, 0.0);
    let norms: [f64; 6] = core::array::from_fn(|r| allocation.row(r).norm());
    let scale = |r: usize| if norms[r] > 0.0 { norms[r] } else { 1.0 };
    let scaled = DMatrix::from_fn(6, NU, |r, c| allocation[(r, c)] / scale(r));
    let target = DVector::from_fn(6, |r, _| wrench[r] / scale(r));
    let squared = scaled
        .svd(true, true)
        .solve(&target, 1e-12)
        .map_err(|_| TrimError::HoverWrench { residual: f64::NAN })?;
    let made = allocation * SVector::<f64, NU>::from_fn(|i, _| squared[i]);
    let residual = (made - wrench).amax();
    if residual.is_nan() || residual > 1e-9 * weight {
        return Err(TrimError::HoverWrench { residual });
    }
    let largest = squared.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
    let mut speeds = [0.0; NU];
    for (i, &s) in squared.iter().enumerate() {
        if s < -1e-12 * largest {
            return Err(TrimError::Hover(MixerError::Infeasible {
                index: i,
                label: labels[i],
                squared_speed: s,
                thrust: weight,
                moments: [0.0; 3],
            }));
        }
        speeds[i] = s.max(0.0).sqrt();
    }
    Ok(speeds)
}

/// Trim for steady rectilinear flight by Newton's method on the generated
/// dynamics and Jacobians, started from the hover trim ([`hover_trim`]).
/// Errors report non-convergence (with the residual), a singular Newton
/// matrix, iterates outside the model's domain and solutions with a
/// negative rotor speed.
pub fn steady_trim<M: Multirotor<{ state::LEN }, NU>, const NU: usize>(
    model: &M,
    condition: &SteadyFlight,
    options: &TrimOptions,
) -> Result<Trim<NU>, TrimError> {
    let names = ["v_n", "v_e", "v_d"];
    for (name, value) in names.iter().zip(condition.velocity_ned) {
        if !value.is_finite() {
            return Err(TrimError::InvalidCondition { name, value });
        }
    }
    if !condition.yaw.is_finite() {
        return Err(TrimError::InvalidCondition {
            name: "yaw",
            value: condition.yaw,
        });
    }
    if options.tolerance.is_nan() || options.tolerance < 0.0 {
        return Err(TrimError::InvalidTolerance {
            tolerance: options.tolerance,
        });
    }
    let v_ned = condition.velocity_ned;
    let psi = condition.yaw;
    let hover = hover_trim(model)?;

    // unknowns z = [phi, theta, n1, ..., nN]
    let mut z = DVector::<f64>::zeros(2 + NU);
    z.rows_mut(2, NU).copy_from_slice(&hover.u);
    let point = |z: &DVector<f64>| {
        // V^b = R_E^b V^E and [dV^b/dphi, dV^b/dtheta] (3x2, column-major)
        let (vb, dvb) = blocks::velocity_body(&[z[0], z[1], psi], &v_ned);
        let mut x = [0.0; 12];
        x[state::PHI] = z[0];
        x[state::THETA] = z[1];
        x[state::PSI] = psi;
        x[state::U..=state::W].copy_from_slice(&vb);
        let u: [f64; NU] = core::array::from_fn(|i| z[2 + i]);
        let dvb_phi = Vector3::from_column_slice(&dvb[0..3]);
        let dvb_theta = Vector3::from_column_slice(&dvb[3..6]);
        (x, u, dvb_phi, dvb_theta)
    };
    let residual_at = |z: &DVector<f64>, iteration: usize| {
        let (x, u, dphi, dtheta) = point(z);
        // the speeds' sign is checked at the end: an iterate may cross zero
        M::check(&x, &u.map(f64::abs)).map_err(|source| TrimError::Domain { iteration, source })?;
        let (f, a, b) = model.linearize(&x, &u);
        // NaN compares false with any tolerance: never let one pass as converged
        if !f.iter().chain(&a).chain(&b).all(|v| v.is_finite()) {
            return Err(TrimError::NotFinite {
                velocity_ned: condition.velocity_ned,
                iteration,
            });
        }
        let r = SVector::<f64, 6>::from_column_slice(&f[6..12]);
        Ok::<_, TrimError>((r, x, u, a, b, dphi, dtheta))
    };

    let mut iterations = 0;
    let (mut r, mut x, mut u, mut a, mut b, mut dphi, mut dtheta) = residual_at(&z, 0)?;
    let mut norm = r.amax();
    while norm > options.tolerance {
        if iterations >= options.max_iterations {
            return Err(TrimError::NotConverged {
                velocity_ned: condition.velocity_ned,
                iterations,
                residual: norm,
            });
        }
        iterations += 1;
        let a_vel = a.fixed_view::<6, 3>(6, 6);
        let mut jac = DMatrix::<f64>::zeros(6, 2 + NU);
        jac.set_column(0, &(a.fixed_view::<6, 1>(6, state::PHI) + a_vel * dphi));
        jac.set_column(1, &(a.fixed_view::<6, 1>(6, state::THETA) + a_vel * dtheta));
        jac.view_mut((0, 2), (6, NU))
            .copy_from(&b.fixed_view::<6, NU>(6, 0));
        let residual = DVector::from_column_slice(r.as_slice());
        let step = if NU == 4 {
            jac.lu().solve(&residual)
        } else {
            // least norm: J^T (J J^T)^-1 r
            (&jac * jac.transpose())
                .lu()
                .solve(&residual)
                .map(|y| jac.transpose() * y)
        }
        .filter(|s| s.iter().all(|v| v.is_finite()))
        .ok_or(TrimError::Singular {
            iteration: iterations,
        })?;
        // damped Newton: halve the step until the residual drops
        let mut scale = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let candidate = &z - &step * scale;
            if let Ok(next) = residual_at(&candidate, iterations) {
                let next_norm = next.0.amax();
                if next_norm < norm {
                    z = candidate;
                    (r, x, u, a, b, dphi, dtheta) = next;
                    norm = next_norm;
                    accepted = true;
                    break;
                }
            }
            scale *= 0.5;
        }
        if !accepted {
            return Err(TrimError::NotConverged {
                velocity_ned: condition.velocity_ned,
                iterations,
                residual: norm,
            });
        }
    }
    if let Some(index) = (0..NU).find(|&i| u[i] < 0.0) {
        return Err(TrimError::NegativeRotorSpeed {
            velocity_ned: condition.velocity_ned,
            index,
            label: M::ROTOR_LABELS[index],
            value: u[index],
        });
    }
    Ok(Trim {
        x,
        u,
        iterations,
        residual: norm,
    })
}
