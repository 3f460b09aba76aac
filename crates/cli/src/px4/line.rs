//! What the two line formats share: a line that sets one parameter, PX4's
//! rule for a parameter name, and a value that must be a finite number.

/// One parameter set by one line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting<'a> {
    /// The parameter's name, as written.
    pub name: &'a str,
    /// Its value.
    pub value: f64,
}

/// A PX4 parameter name: letters, digits and `_`.
pub fn is_name(text: &str) -> bool {
    !text.is_empty() && text.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
}

/// A value that is not a finite number.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{name}: value `{text}` is not a finite number")]
pub struct NotFinite {
    /// The parameter.
    pub name: String,
    /// The value as written.
    pub text: String,
}

/// The value `text` of parameter `name`: a finite number.
pub fn value(name: &str, text: &str) -> Result<f64, NotFinite> {
    text.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| NotFinite {
            name: name.to_string(),
            text: text.to_string(),
        })
}
