//! What the package adds to the generated run-time interface
//! (`drone_dynamics::SliceModel`, `AnyModel` in either precision): the
//! numpy dtype of each precision and the rounding of a Python float to it.

/// `f64` or `f32`, as numpy holds them.
pub trait Real: numpy::Element + Copy + Default + Send + Sync {
    /// The numpy dtype.
    const DTYPE: &'static str;
    /// `value` in this precision (rounded once to `f32`).
    fn narrow(value: f64) -> Self;
}

impl Real for f64 {
    const DTYPE: &'static str = "float64";
    fn narrow(value: f64) -> f64 {
        value
    }
}

impl Real for f32 {
    const DTYPE: &'static str = "float32";
    #[allow(clippy::cast_possible_truncation)] // the rounding is the point
    fn narrow(value: f64) -> f32 {
        value as f32
    }
}
