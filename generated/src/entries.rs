//! What the value of a vector entry must obey, and the range it is sampled
//! from: the types of the generated `CONSTRAINTS` and `SAMPLES` tables,
//! which the derivation declares per entry (`codegen/params.py`) and the IR
//! carries.

use crate::error::ParamError;

/// What the value of one entry must obey.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Constraint {
    /// `value > 0`.
    Positive,
    /// `value >= 0`.
    NonNegative,
    /// Any finite value.
    Free,
    /// `min <= value <= max`.
    Range {
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
}

impl Constraint {
    /// Whether `value` is finite and obeys the constraint.
    #[must_use]
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Constraint::Positive => value > 0.0,
                Constraint::NonNegative => value >= 0.0,
                Constraint::Free => true,
                Constraint::Range { min, max } => min <= value && value <= max,
            }
    }

    /// `Ok` when `value` is finite and obeys the constraint.
    ///
    /// # Errors
    ///
    /// [`ParamError::NotFinite`], [`ParamError::NotPositive`],
    /// [`ParamError::Negative`] or [`ParamError::OutOfRange`], naming the
    /// parameter `name` and the value.
    pub fn check(self, name: &'static str, value: f64) -> Result<(), ParamError> {
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name, value });
        }
        if self.admits(value) {
            return Ok(());
        }
        Err(match self {
            Constraint::Positive => ParamError::NotPositive { name, value },
            Constraint::NonNegative => ParamError::Negative { name, value },
            Constraint::Range { min, max } => ParamError::OutOfRange {
                name,
                value,
                min,
                max,
            },
            Constraint::Free => unreachable!("a finite value obeys `Free`"),
        })
    }
}

/// The range one entry is drawn from by tests and sweeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sample {
    /// Uniform in `[min, max]`.
    Uniform {
        /// Low end.
        min: f64,
        /// High end.
        max: f64,
    },
    /// Uniform in `log(value)` over `[min, max]`, `0 < min`: for scales
    /// that span decades (mass, inertia).
    LogUniform {
        /// Low end, positive.
        min: f64,
        /// High end.
        max: f64,
    },
}

impl Sample {
    /// `(min, max)`.
    #[must_use]
    pub const fn bounds(self) -> (f64, f64) {
        match self {
            Sample::Uniform { min, max } | Sample::LogUniform { min, max } => (min, max),
        }
    }

    /// The value at fraction `t` of the range (`t` in `[0, 1]`: `min` at 0,
    /// `max` at 1), linear or logarithmic: a uniform `t` draws from the range.
    #[must_use]
    pub fn at(self, t: f64) -> f64 {
        match self {
            Sample::Uniform { min, max } => min + (max - min) * t,
            Sample::LogUniform { min, max } => {
                let (low, high) = (crate::math::log(min), crate::math::log(max));
                crate::math::exp(low + (high - low) * t).clamp(min, max)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constraints_name_the_parameter_and_the_rule() {
        assert_eq!(Constraint::Positive.check("m", 1.0), Ok(()));
        assert_eq!(
            Constraint::Positive.check("m", 0.0),
            Err(ParamError::NotPositive {
                name: "m",
                value: 0.0
            })
        );
        assert_eq!(Constraint::NonNegative.check("Kc", 0.0), Ok(()));
        assert_eq!(
            Constraint::NonNegative.check("Kc", -0.1),
            Err(ParamError::Negative {
                name: "Kc",
                value: -0.1
            })
        );
        assert_eq!(Constraint::Free.check("CT1", -5.0), Ok(()));
        assert!(matches!(
            Constraint::Free.check("CT1", f64::NAN),
            Err(ParamError::NotFinite { name: "CT1", .. })
        ));
        let unit = Constraint::Range {
            min: -1.0,
            max: 1.0,
        };
        assert_eq!(unit.check("q_w", 1.0), Ok(()));
        assert_eq!(
            unit.check("q_w", 1.5),
            Err(ParamError::OutOfRange {
                name: "q_w",
                value: 1.5,
                min: -1.0,
                max: 1.0
            })
        );
        assert!(matches!(
            Constraint::Positive.check("m", f64::INFINITY),
            Err(ParamError::NotFinite { name: "m", .. })
        ));
    }

    #[test]
    fn samples_map_the_unit_interval_onto_the_range() {
        let linear = Sample::Uniform {
            min: -2.0,
            max: 6.0,
        };
        assert_eq!(
            [linear.at(0.0), linear.at(0.5), linear.at(1.0)],
            [-2.0, 2.0, 6.0]
        );
        let log = Sample::LogUniform {
            min: 1e-3,
            max: 10.0,
        };
        // the ends and the geometric mean sqrt(1e-3 * 10) = 0.1 in the middle,
        // to the rounding of exp(ln(.))
        for (t, expected) in [(0.0, 1e-3), (0.5, 0.1), (1.0, 10.0)] {
            let value = log.at(t);
            assert!(
                (value - expected).abs() <= 4.0 * f64::EPSILON * expected,
                "{value} at {t}"
            );
            assert!((1e-3..=10.0).contains(&value));
        }
        assert_eq!(log.bounds(), (1e-3, 10.0));
    }
}
