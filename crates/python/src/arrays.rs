//! numpy arrays in and out: the arguments read as C-contiguous arrays of
//! the model's dtype (without a copy when they are one already; other
//! real dtypes and layouts converted by numpy, anything else refused with
//! the argument's name), their shapes checked against the model's sizes,
//! and the results created as C-contiguous arrays.

use numpy::{Element, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// `obj` as a C-contiguous array of `R`, named `name` in the errors.
pub fn real_array<'py, R: Element>(
    name: &str,
    dtype: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArrayDyn<'py, R>> {
    if let Ok(array) = obj.cast::<PyArrayDyn<R>>()
        && array.is_c_contiguous()
    {
        return Ok(array.readonly());
    }
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let array = numpy.call_method1("asarray", (obj,)).map_err(|error| {
        PyTypeError::new_err(format!("{name}: not an array of numbers ({error})"))
    })?;
    let kind: char = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind, 'f' | 'i' | 'u') {
        let found = array.getattr("dtype")?.str()?;
        return Err(PyTypeError::new_err(format!(
            "{name}: expected real numbers ({dtype}), got an array of dtype {found}"
        )));
    }
    let converted = numpy.call_method1("ascontiguousarray", (array, dtype))?;
    Ok(converted.cast_into::<PyArrayDyn<R>>()?.readonly())
}

/// `(a, b, ...)`, as Python prints a shape.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => {
            let items: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", items.join(", "))
        }
    }
}

/// One point, or a batch of `N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Points {
    /// `x` of shape `(nx,)`, `u` of shape `(nu,)`.
    One,
    /// `x` of shape `(N, nx)`, `u` of shape `(N, nu)`.
    Many(usize),
}

impl Points {
    /// The shape of a result of `dims` per point.
    pub fn shape(self, dims: &[usize]) -> Vec<usize> {
        match self {
            Points::One => dims.to_vec(),
            Points::Many(n) => std::iter::once(n).chain(dims.iter().copied()).collect(),
        }
    }
}

/// The points of `x` and `u` of the model `model` (`nx` states, `nu`
/// inputs): one when `x` is a vector, a batch when it is a matrix; an
/// error naming the argument and both shapes otherwise.
pub fn points(model: &str, (nx, nu): (usize, usize), x: &[usize], u: &[usize]) -> PyResult<Points> {
    let wrong = |name: &str, expected: String, got: &[usize]| {
        PyValueError::new_err(format!(
            "{name}: model `{model}` expects shape {expected}, got {}",
            shape_text(got)
        ))
    };
    match *x {
        [n] if n == nx => match *u {
            [m] if m == nu => Ok(Points::One),
            _ => Err(wrong("u", format!("({nu},) as x is one state"), u)),
        },
        [n, m] if m == nx => match *u {
            [k, m] if k == n && m == nu => Ok(Points::Many(n)),
            _ => Err(wrong("u", format!("({n}, {nu}) as x is {n} states"), u)),
        },
        _ => Err(wrong("x", format!("({nx},) or (N, {nx})"), x)),
    }
}

/// A new C-contiguous array of `R` of this shape, zeros.
pub fn output<'py, R: Element>(py: Python<'py>, shape: &[usize]) -> Bound<'py, PyArrayDyn<R>> {
    PyArrayDyn::<R>::zeros(py, shape, false)
}

/// The values of an array [`output`] made, to fill before Python sees it.
#[allow(
    clippy::mut_from_ref,
    reason = "a numpy array is shared mutable memory behind a Python reference; exclusive here because it is new"
)]
pub fn values_mut<'a, R: Element>(array: &'a Bound<'_, PyArrayDyn<R>>) -> PyResult<&'a mut [R]> {
    // SAFETY: `array` is new (from `output`), C-contiguous, and no other
    // reference to it exists until it is returned to Python, after the
    // slice is last used.
    Ok(unsafe { array.as_slice_mut() }?)
}

/// `column_major` (`rows x cols`) written row-major into `row_major`.
pub fn transpose_into<R: Copy>(column_major: &[R], rows: usize, row_major: &mut [R]) {
    let cols = column_major.len() / rows;
    for (j, column) in column_major.chunks_exact(rows).enumerate() {
        for (i, &value) in column.iter().enumerate() {
            row_major[i * cols + j] = value;
        }
    }
}
