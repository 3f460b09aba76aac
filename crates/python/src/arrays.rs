//! numpy arrays in and out: the arguments read as C-contiguous arrays of
//! the model's dtype (without a copy when they are one already; other
//! real dtypes and layouts converted by numpy, anything else refused with
//! the argument's name), their shapes checked against the model's sizes,
//! and the results created as C-contiguous arrays.

use numpy::{
    Element, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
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

/// Where a result goes: a new array, or the caller's `out` (borrowed for
/// writing, so that it cannot be an argument of the same call).
pub enum Destination<'py, R: Element> {
    /// A new array ([`output`]).
    New(Bound<'py, PyArrayDyn<R>>),
    /// The caller's array, borrowed for writing.
    Given(PyReadwriteArrayDyn<'py, R>, Bound<'py, PyAny>),
}

impl<'py, R: Element> Destination<'py, R> {
    /// `out` when given (checked to be a writeable C-contiguous array of
    /// `R` of this shape, not overlapping an argument), else a new array.
    pub fn new(
        py: Python<'py>,
        dtype: &str,
        out: Option<&Bound<'py, PyAny>>,
        shape: &[usize],
    ) -> PyResult<Self> {
        let Some(out) = out else {
            return Ok(Destination::New(output(py, shape)));
        };
        let expected = format!(
            "out: expected a writeable C-contiguous numpy array of dtype {dtype} and shape {}",
            shape_text(shape)
        );
        let array = out.cast::<PyArrayDyn<R>>().map_err(|_| {
            let found = out
                .getattr("dtype")
                .map_or_else(|_| out.get_type().to_string(), |d| d.to_string());
            PyTypeError::new_err(format!("{expected}, got {found}"))
        })?;
        if array.shape() != shape || !array.is_c_contiguous() {
            let layout = if array.is_c_contiguous() {
                ""
            } else {
                ", not C-contiguous"
            };
            return Err(PyValueError::new_err(format!(
                "{expected}, got shape {}{layout}",
                shape_text(array.shape())
            )));
        }
        let writer = array.try_readwrite().map_err(|error| {
            PyValueError::new_err(format!(
                "out: {error} (out must be writeable and not share memory with x or u)"
            ))
        })?;
        Ok(Destination::Given(writer, out.clone()))
    }

    /// The values to fill.
    pub fn values(&mut self) -> PyResult<&mut [R]> {
        match self {
            Destination::New(array) => values_mut(array),
            Destination::Given(writer, _) => Ok(writer.as_slice_mut()?),
        }
    }

    /// The array, for Python.
    pub fn into_any(self) -> Bound<'py, PyAny> {
        match self {
            Destination::New(array) => array.into_any(),
            Destination::Given(_, out) => out,
        }
    }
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
