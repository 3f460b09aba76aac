//! The SVG plot: position, attitude (degrees) and rotor speeds against time.
//!
//! The attitude panel shows the Euler angles (of the quaternion, for the
//! 13-state), and for the quaternion state also the unwrapped
//! [`flip_pitch`](crate::flip_pitch), which goes on past 90 deg where
//! `theta` turns back and roll and yaw jump by 180 deg.

use crate::run::{SimError, Trajectory};
use crate::state::FlightState;
use core::f64::consts::PI;
use drone_dynamics::state;
use plotters::prelude::*;

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// One panel: a title, a y label and named series of `(t, value)`.
struct Panel {
    title: &'static str,
    y_label: &'static str,
    series: Vec<(&'static str, Vec<(f64, f64)>)>,
}

fn range(panel: &Panel) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, points) in &panel.series {
        for &(_, v) in points {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    // `hi - lo` and the padded ends may overflow for extreme data, and plotters
    // loops forever on an infinite range: pad without overflow, then keep the
    // span finite (what lies beyond is clipped)
    let pad = (hi * 0.05 - lo * 0.05).max(1e-3 * hi.abs().max(1.0));
    let limit = f64::MAX / 4.0;
    ((lo - pad).max(-limit), (hi + pad).min(limit))
}

fn panels<const N: usize, const NU: usize>(trajectory: &Trajectory<N, NU>) -> [Panel; 3]
where
    [f64; N]: FlightState,
{
    let column = |f: &dyn Fn(&crate::run::Sample<N, NU>) -> f64| -> Vec<(f64, f64)> {
        trajectory.samples.iter().map(|s| (s.t, f(s))).collect()
    };
    let deg = 180.0 / PI;
    let mut attitude: Vec<(&'static str, Vec<(f64, f64)>)> = (state::PHI..=state::PSI)
        .map(|i| (state::LABELS[i], column(&|s| s.x.to_euler_state()[i] * deg)))
        .collect();
    if !<[f64; N] as FlightState>::GIMBAL_LOCK {
        let pitch = trajectory.unwrapped_pitch();
        let points = trajectory
            .samples
            .iter()
            .zip(pitch)
            .map(|(s, p)| (s.t, p * deg))
            .collect();
        attitude.push(("pitch (unwrapped)", points));
    }
    [
        Panel {
            title: "position (NED)",
            y_label: "m",
            series: (state::P_N..=state::P_D)
                .map(|i| (state::LABELS[i], column(&|s| s.x[i])))
                .collect(),
        },
        Panel {
            title: "attitude",
            y_label: "deg",
            series: attitude,
        },
        Panel {
            title: "rotor speeds",
            y_label: "rev/s",
            series: (0..NU)
                .map(|i| (trajectory.rotor_labels[i], column(&|s| s.u[i])))
                .collect(),
        },
    ]
}

/// Draws the three panels of `trajectory` into the SVG file `path`.
pub fn plot_svg<const N: usize, const NU: usize>(
    trajectory: &Trajectory<N, NU>,
    path: &str,
) -> Result<(), SimError>
where
    [f64; N]: FlightState,
{
    draw(trajectory, None, path)
}

/// [`plot_svg`] with a second run of the same vehicle drawn thin behind it
/// in the same colors, `name` in the legend (another controller in the same
/// scenario).
pub fn plot_svg_compare<const N: usize, const M: usize, const NU: usize>(
    trajectory: &Trajectory<N, NU>,
    comparison: &Trajectory<M, NU>,
    name: &str,
    path: &str,
) -> Result<(), SimError>
where
    [f64; N]: FlightState,
    [f64; M]: FlightState,
{
    let t_end = comparison.last().map_or(0.0, |s| s.t);
    draw(trajectory, Some((name, panels(comparison), t_end)), path)
}

fn draw<const N: usize, const NU: usize>(
    trajectory: &Trajectory<N, NU>,
    comparison: Option<(&str, [Panel; 3], f64)>,
    path: &str,
) -> Result<(), SimError>
where
    [f64; N]: FlightState,
{
    let fail = |e: &dyn std::fmt::Display| SimError::Plot {
        path: path.to_string(),
        message: e.to_string(),
    };
    let t_other = comparison.as_ref().map_or(0.0, |c| c.2);
    let t_end = trajectory
        .last()
        .map_or(1.0, |s| s.t)
        .max(t_other)
        .max(1e-9);
    let (name, mut others) = match comparison {
        Some((name, panels, _)) => (name, panels.map(Some)),
        None => ("", [None, None, None]),
    };
    let root = SVGBackend::new(path, (900, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let areas = root.split_evenly((3, 1));
    for ((area, panel), other) in areas.iter().zip(panels(trajectory)).zip(&mut others) {
        let (mut lo, mut hi) = range(&panel);
        if let Some(other) = other {
            let (other_lo, other_hi) = range(other);
            (lo, hi) = (lo.min(other_lo), hi.max(other_hi));
        }
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, lo..hi)
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(panel.y_label)
            .draw()
            .map_err(|e| fail(&e))?;
        if let Some(other) = other.take() {
            for (k, (_, points)) in other.series.into_iter().enumerate() {
                let color = COLORS[k % COLORS.len()].mix(0.5);
                let series = chart
                    .draw_series(LineSeries::new(points, color.stroke_width(1)))
                    .map_err(|e| fail(&e))?;
                if k == 0 {
                    series.label(format!("thin: {name}")).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5))
                    });
                }
            }
        }
        for (k, (label, points)) in panel.series.into_iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(|e| fail(&e))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
