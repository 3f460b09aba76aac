//! The discrete forms of a linearization `dx[k+1] = Ad dx[k] + Bd du[k]`
//! about the trim, one [`Discrete`] each: the zero-order hold of the
//! continuous `(A, B)`, and the Jacobians of one RK4 step.

use crate::error::CliError;
use crate::table::format_number;
use drone_dynamics::nalgebra::SMatrix;
use dronegen_control::discretize_zoh;

/// One discrete-time model `dx[k+1] = Ad dx[k] + Bd du[k]` about the trim:
/// its JSON keys and table titles, matrices flat, column-major.
pub struct Discrete {
    pub a_key: &'static str,
    pub b_key: &'static str,
    pub a_title: String,
    pub b_title: String,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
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
    .map_err(|source| CliError::Discretize { source })?;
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
pub fn discrete_forms<const N: usize, const M: usize>(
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
