//! The Python package `dronegen`: every model the generated crate compiles,
//! by name, over numpy arrays, through the run-time model interface
//! (`drone_dynamics::AnyModel` and its `f32` twin). Nothing here names a
//! model: a model added to the IR folder is in the package when it is
//! rebuilt.
//!
//! Arrays are row-major as numpy's are: `A[i, j] = df_i/dx_j`. One state
//! `x` of shape `(nx,)` with `u` of shape `(nu,)` gives one result; `x` of
//! shape `(N, nx)` with `u` of shape `(N, nu)` gives `N` results in one call,
//! with the GIL released. The stub `dronegen.pyi` documents every name.

mod arrays;
mod interface;

use arrays::{Destination, Points, output, points, real_array, transpose_into, values_mut};
use drone_dynamics::f32 as single;
use drone_dynamics::{
    AnyModel, Attitude, Model, ModelInfo, ModelType, ModelVisitor, Multirotor, SliceModel,
};
use interface::Real;
use numpy::PyArrayDyn;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// The model in the precision asked for.
#[allow(
    clippy::large_enum_variant,
    reason = "one per Python object, which lives on the heap"
)]
enum Inner {
    F64(AnyModel),
    F32(single::AnyModel),
}

/// `$body` with `$model` bound to the model of `$self` in its precision.
macro_rules! with_model {
    ($self:expr, $model:ident => $body:expr) => {
        match &$self.inner {
            Inner::F64($model) => $body,
            Inner::F32($model) => $body,
        }
    };
}

/// One model of `dronegen.models()` with its parameters, validated once.
#[pyclass(frozen, module = "dronegen", name = "Model")]
struct PyModel {
    /// The model of the parameters given, in `f64` (the `f32` model's
    /// source, and what `hover_trim` solves).
    wide: AnyModel,
    inner: Inner,
    info: ModelInfo,
}

fn value_error(message: String) -> PyErr {
    PyValueError::new_err(message)
}

/// What the model refuses, as Python's `ValueError` with its message.
fn refused(error: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// The named parameters of a `params` dict.
fn named_params(params: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let Some(params) = params else {
        return Ok(Vec::new());
    };
    params
        .iter()
        .map(|(name, value)| {
            let name: String = name.extract().map_err(|_| {
                PyTypeError::new_err(format!("params: a key is not a parameter name: {name}"))
            })?;
            let value: f64 = value.extract().map_err(|_| {
                PyTypeError::new_err(format!("params['{name}']: not a real number: {value}"))
            })?;
            Ok((name, value))
        })
        .collect()
}

/// Runs `work` over the points, with the GIL released for a batch; an
/// error of a batch names its row.
fn run<R: Send + Sync>(
    py: Python<'_>,
    points: Points,
    (nx, nu): (usize, usize),
    (x, u): (&[R], &[R]),
    mut work: impl FnMut(usize, &[R], &[R]) -> Result<(), String> + Send,
) -> PyResult<()> {
    match points {
        Points::One => work(0, x, u).map_err(value_error),
        Points::Many(_) => py
            .detach(|| {
                for (k, (x, u)) in x.chunks_exact(nx).zip(u.chunks_exact(nu)).enumerate() {
                    work(k, x, u).map_err(|e| format!("row {k}: {e}"))?;
                }
                Ok(())
            })
            .map_err(value_error),
    }
}

/// The arguments of one call: the model's sizes, `x` and `u` read as
/// arrays of its dtype, and how many points they hold.
struct Call<'py, R: numpy::Element> {
    nx: usize,
    nu: usize,
    x: numpy::PyReadonlyArrayDyn<'py, R>,
    u: numpy::PyReadonlyArrayDyn<'py, R>,
    points: Points,
}

impl<'py, R: Real> Call<'py, R> {
    fn new(info: &ModelInfo, x: &Bound<'py, PyAny>, u: &Bound<'py, PyAny>) -> PyResult<Self> {
        use numpy::PyUntypedArrayMethods;
        let (nx, nu) = (info.state_len(), info.input_len());
        let x = real_array::<R>("x", R::DTYPE, x)?;
        let u = real_array::<R>("u", R::DTYPE, u)?;
        let points = points(info.name, (nx, nu), x.shape(), u.shape())?;
        Ok(Call {
            nx,
            nu,
            x,
            u,
            points,
        })
    }

    fn output(&self, py: Python<'py>, dims: &[usize]) -> Bound<'py, PyArrayDyn<R>> {
        output::<R>(py, &self.points.shape(dims))
    }
}

fn dynamics<'py, I: SliceModel<Real: Real>>(
    py: Python<'py>,
    model: &I,
    info: &ModelInfo,
    (x, u): (&Bound<'py, PyAny>, &Bound<'py, PyAny>),
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let call = Call::<I::Real>::new(info, x, u)?;
    let (x, u) = (call.x.as_slice()?, call.u.as_slice()?);
    let shape = call.points.shape(&[call.nx]);
    let mut out = Destination::<I::Real>::new(py, I::Real::DTYPE, out, &shape)?;
    let values = out.values()?;
    match call.points {
        Points::One => {
            model.check(x, u).map_err(refused)?;
            model.dynamics(x, u, values).map_err(refused)?;
        }
        Points::Many(_) => py
            .detach(|| {
                model.check_batch(x, u).map_err(|e| e.to_string())?;
                model
                    .dynamics_batch(x, u, values)
                    .map_err(|e| e.to_string())
            })
            .map_err(value_error)
            .map(drop)?,
    }
    Ok(out.into_any())
}

/// `(A, B)`, or `(f, A, B)` with `with_f`.
fn jacobians<'py, I: SliceModel<Real: Real>>(
    py: Python<'py>,
    model: &I,
    info: &ModelInfo,
    (x, u): (&Bound<'py, PyAny>, &Bound<'py, PyAny>),
    with_f: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    let call = Call::<I::Real>::new(info, x, u)?;
    let (nx, nu) = (call.nx, call.nu);
    let (x, u) = (call.x.as_slice()?, call.u.as_slice()?);
    let f = call.output(py, &[nx]);
    let a = call.output(py, &[nx, nx]);
    let b = call.output(py, &[nx, nu]);
    let (fs, as_, bs) = (values_mut(&f)?, values_mut(&a)?, values_mut(&b)?);
    // The interface's column-major matrices of one point, transposed into
    // the point's row-major block.
    let mut column_major = vec![I::Real::default(); nx * (nx + nu)];
    run(py, call.points, (nx, nu), (x, u), |k, x, u| {
        model.check(x, u).map_err(|e| e.to_string())?;
        let (a_cm, b_cm) = column_major.split_at_mut(nx * nx);
        if with_f {
            let f_k = &mut fs[k * nx..(k + 1) * nx];
            model.dynamics_and_jacobians(x, u, f_k, a_cm, b_cm)
        } else {
            model.jacobians(x, u, a_cm, b_cm)
        }
        .map_err(|e| e.to_string())?;
        transpose_into(a_cm, nx, &mut as_[k * nx * nx..(k + 1) * nx * nx]);
        transpose_into(b_cm, nx, &mut bs[k * nx * nu..(k + 1) * nx * nu]);
        Ok(())
    })?;
    let items = if with_f {
        vec![f.into_any(), a.into_any(), b.into_any()]
    } else {
        vec![a.into_any(), b.into_any()]
    };
    PyTuple::new(py, items)
}

/// `x_next`, or `(x_next, F, G)` with `with_jacobians`.
fn step<'py, I: SliceModel<Real: Real>>(
    py: Python<'py>,
    model: &I,
    info: &ModelInfo,
    (x, u, dt): (&Bound<'py, PyAny>, &Bound<'py, PyAny>, f64),
    out: Option<&Bound<'py, PyAny>>,
    with_jacobians: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let call = Call::<I::Real>::new(info, x, u)?;
    let (nx, nu) = (call.nx, call.nu);
    let (x, u) = (call.x.as_slice()?, call.u.as_slice()?);
    let dt = I::Real::narrow(dt);
    let mut x_next =
        Destination::<I::Real>::new(py, I::Real::DTYPE, out, &call.points.shape(&[nx]))?;
    let xs = x_next.values()?;
    if !with_jacobians {
        match call.points {
            Points::One => model.step(x, u, dt, xs).map_err(refused)?,
            Points::Many(_) => py
                .detach(|| model.step_batch(x, u, dt, xs))
                .map_err(refused)
                .map(drop)?,
        }
        return Ok(x_next.into_any());
    }
    let f = call.output(py, &[nx, nx]);
    let g = call.output(py, &[nx, nu]);
    let (fs, gs) = (values_mut(&f)?, values_mut(&g)?);
    let mut column_major = vec![I::Real::default(); nx * (nx + nu)];
    run(py, call.points, (nx, nu), (x, u), |k, x, u| {
        let (f_cm, g_cm) = column_major.split_at_mut(nx * nx);
        let x_next = &mut xs[k * nx..(k + 1) * nx];
        model
            .step_and_jacobians(x, u, dt, x_next, f_cm, g_cm)
            .map_err(|e| e.to_string())?;
        transpose_into(f_cm, nx, &mut fs[k * nx * nx..(k + 1) * nx * nx]);
        transpose_into(g_cm, nx, &mut gs[k * nx * nu..(k + 1) * nx * nu]);
        Ok(())
    })?;
    Ok(PyTuple::new(py, [x_next.into_any(), f.into_any(), g.into_any()])?.into_any())
}

fn check<I: SliceModel<Real: Real>>(
    py: Python<'_>,
    model: &I,
    info: &ModelInfo,
    x: &Bound<'_, PyAny>,
    u: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let call = Call::<I::Real>::new(info, x, u)?;
    let (x, u) = (call.x.as_slice()?, call.u.as_slice()?);
    run(py, call.points, (call.nx, call.nu), (x, u), |_, x, u| {
        model.check(x, u).map_err(|e| e.to_string())
    })
}

/// A rotor-speed model's hover trim `(x, u)`: the state in the model's
/// attitude, solved on its Euler-angle twin in `f64`.
struct HoverTrim;

impl ModelVisitor for HoverTrim {
    type Output = Result<(Vec<f64>, Vec<f64>), String>;
    fn visit<M: Model>(self, _: &M) -> Self::Output {
        Err(format!(
            "hover_trim: model `{}` has no rotor speeds to trim (the rotor-speed models: every multirotor)",
            M::NAME
        ))
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
        model: &M,
    ) -> Self::Output {
        let euler = <M::Euler as Model>::new(*model.params()).map_err(|e| e.to_string())?;
        let trim = dronegen_control::hover_trim(&euler).map_err(|e| e.to_string())?;
        let x = M::from_euler_state(&trim.x);
        Ok((x.as_ref().to_vec(), trim.u.to_vec()))
    }
}

/// A multirotor's airframe name.
struct Airframe;

impl ModelVisitor for Airframe {
    type Output = Option<&'static str>;
    fn visit<M: Model>(self, _: &M) -> Self::Output {
        None
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
        _: &M,
    ) -> Self::Output {
        Some(M::AIRFRAME)
    }
}

/// The values in the precision of `_model` (which only names it), as a new array.
fn array_of<'py, I: SliceModel<Real: Real>>(
    py: Python<'py>,
    _model: &I,
    values: &[f64],
) -> PyResult<Bound<'py, PyAny>> {
    let array = output::<I::Real>(py, &[values.len()]);
    for (out, &value) in values_mut(&array)?.iter_mut().zip(values) {
        *out = I::Real::narrow(value);
    }
    Ok(array.into_any())
}

#[pymethods]
impl PyModel {
    #[new]
    #[pyo3(signature = (name, params = None, precision = "f64"))]
    fn new(name: &str, params: Option<&Bound<'_, PyDict>>, precision: &str) -> PyResult<Self> {
        let given = named_params(params)?;
        let named: Vec<(&str, f64)> = given.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        let wide = AnyModel::new(name, &named).map_err(|e| value_error(e.to_string()))?;
        let inner = match precision {
            "f64" => Inner::F64(wide),
            "f32" => Inner::F32(
                single::AnyModel::new(name, &named).map_err(|e| value_error(e.to_string()))?,
            ),
            other => {
                return Err(value_error(format!(
                    "precision: expected \"f64\" or \"f32\", got {other:?}"
                )));
            }
        };
        Ok(PyModel {
            wide,
            inner,
            info: wide.info(),
        })
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &'static str {
        self.info.name
    }

    /// `"f64"` or `"f32"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            Inner::F64(_) => "f64",
            Inner::F32(_) => "f32",
        }
    }

    /// The numpy dtype of every array in and out.
    #[getter]
    fn dtype(&self) -> &'static str {
        match self.inner {
            Inner::F64(_) => f64::DTYPE,
            Inner::F32(_) => f32::DTYPE,
        }
    }

    /// `"multirotor"` or `"rigid_body"`.
    #[getter]
    fn model_type(&self) -> &'static str {
        match self.info.model_type {
            ModelType::Multirotor => "multirotor",
            ModelType::RigidBody => "rigid_body",
        }
    }

    /// A multirotor's airframe (`codegen/airframes/NAME.toml`), else `None`.
    #[getter]
    fn airframe(&self) -> Option<&'static str> {
        self.wide.visit(Airframe)
    }

    /// `"euler"` or `"quaternion"`.
    #[getter]
    fn attitude(&self) -> &'static str {
        Attitude::name(self.info.attitude)
    }

    /// Number of states.
    #[getter]
    fn nx(&self) -> usize {
        self.info.state_len()
    }

    /// Number of inputs.
    #[getter]
    fn nu(&self) -> usize {
        self.info.input_len()
    }

    #[getter]
    fn state_labels(&self) -> Vec<&'static str> {
        self.info.state_labels.to_vec()
    }

    #[getter]
    fn state_units(&self) -> Vec<&'static str> {
        self.info.state_units.to_vec()
    }

    #[getter]
    fn input_labels(&self) -> Vec<&'static str> {
        self.info.input_labels.to_vec()
    }

    #[getter]
    fn input_units(&self) -> Vec<&'static str> {
        self.info.input_units.to_vec()
    }

    #[getter]
    fn param_units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let units = PyDict::new(py);
        for (name, unit) in self.info.param_names.iter().zip(self.info.param_units) {
            units.set_item(name, unit)?;
        }
        Ok(units)
    }

    /// The parameters the model evaluates with (for `"f32"`, the values
    /// rounded to `f32`), by name, in the model's order.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let params = PyDict::new(py);
        for &name in self.info.param_names {
            let value = with_model!(self, model => SliceModel::param(model, name));
            params.set_item(name, value)?;
        }
        Ok(params)
    }

    fn __repr__(&self) -> String {
        format!(
            "dronegen.Model({:?}, precision={:?})",
            self.info.name,
            self.precision()
        )
    }

    /// `f(x, u)`: `(nx,)`, or `(N, nx)` for a batch; into `out` when given.
    #[pyo3(signature = (x, u, out = None))]
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, model => dynamics(py, model, &self.info, (x, u), out))
    }

    /// `(A, B)`: `A = df/dx`, `B = df/du`.
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        with_model!(self, model => jacobians(py, model, &self.info, (x, u), false))
    }

    /// `(f, A, B)` in one pass.
    fn dynamics_and_jacobians<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        with_model!(self, model => jacobians(py, model, &self.info, (x, u), true))
    }

    /// One RK4 step of length `dt` (s), input held; into `out` when given.
    #[pyo3(signature = (x, u, dt, out = None))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        dt: f64,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, model => step(py, model, &self.info, (x, u, dt), out, false))
    }

    /// `(x_next, F, G)`: the RK4 step and `F = dx_next/dx`, `G = dx_next/du`.
    fn step_and_jacobians<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        with_model!(self, model => step(py, model, &self.info, (x, u, dt), None, true))
    }

    /// Raises `ValueError` when `x` or `u` breaks a rule of the model.
    fn check(&self, py: Python<'_>, x: &Bound<'_, PyAny>, u: &Bound<'_, PyAny>) -> PyResult<()> {
        with_model!(self, model => check(py, model, &self.info, x, u))
    }

    /// The hover trim `(x, u)` of a rotor-speed model.
    fn hover_trim<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let (x, u) = self.wide.visit(HoverTrim).map_err(value_error)?;
        let (x, u) =
            with_model!(self, model => (array_of(py, model, &x)?, array_of(py, model, &u)?));
        PyTuple::new(py, [x, u])
    }
}

/// The names of the compiled models, for `dronegen.Model(name)`.
#[pyfunction]
fn models() -> Vec<&'static str> {
    drone_dynamics::MODELS.to_vec()
}

#[pymodule]
fn dronegen(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<PyModel>()?;
    module.add_function(wrap_pyfunction!(models, module)?)?;
    Ok(())
}
