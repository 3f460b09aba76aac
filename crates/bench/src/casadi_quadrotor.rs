//! The quadrotor's CasADi C functions with the signatures of the generated
//! Rust: `x`, `u` in, `f`, `A`, `B` out, parameters fixed at construction;
//! in `f64` ([`CasadiQuadrotor`]) and from the single-precision build of the
//! same C file in `f32` ([`CasadiQuadrotorF32`]).

use drone_dynamics::{QuadrotorParams, state};

use crate::casadi::{self, CasadiError, EntryPoints, Function, Real};
use crate::sparsity::Sparsity;

const NX: usize = state::LEN;
const NU: usize = 4;
const NP: usize = QuadrotorParams::LEN;

/// The C library's functions of one `casadi_real`.
pub trait Library: Real {
    /// `quadrotor_dynamics` of the library.
    const DYNAMICS: EntryPoints<Self>;
    /// `quadrotor_jacobians`.
    const JACOBIANS: EntryPoints<Self>;
    /// `quadrotor_dynamics_and_jacobians`.
    const DYNAMICS_AND_JACOBIANS: EntryPoints<Self>;
}

impl Library for f64 {
    const DYNAMICS: EntryPoints<Self> = casadi::QUADROTOR_DYNAMICS;
    const JACOBIANS: EntryPoints<Self> = casadi::QUADROTOR_JACOBIANS;
    const DYNAMICS_AND_JACOBIANS: EntryPoints<Self> = casadi::QUADROTOR_DYNAMICS_AND_JACOBIANS;
}

impl Library for f32 {
    const DYNAMICS: EntryPoints<Self> = casadi::QUADROTOR_F32_DYNAMICS;
    const JACOBIANS: EntryPoints<Self> = casadi::QUADROTOR_F32_JACOBIANS;
    const DYNAMICS_AND_JACOBIANS: EntryPoints<Self> = casadi::QUADROTOR_F32_DYNAMICS_AND_JACOBIANS;
}

/// CasADi's C code of `quadrotor::{dynamics, jacobians, dynamics_and_jacobians}`,
/// compiled with `casadi_real` `T`.
///
/// CasADi writes only structural non-zeros; the `*_nonzeros` methods return
/// them as CasADi does (buffers owned by `self`, no allocation), the others
/// scatter them into dense column-major arrays like the generated Rust
/// returns (for comparing numbers; the benchmarks time the non-zero form).
#[derive(Debug)]
pub struct CasadiQuadrotor<T: Library = f64> {
    params: [T; NP],
    dynamics: Function<T>,
    jacobians: Function<T>,
    dynamics_and_jacobians: Function<T>,
    a_pattern: Sparsity,
    b_pattern: Sparsity,
    a_nonzeros: Vec<T>,
    b_nonzeros: Vec<T>,
    a_indices: Vec<usize>,
    b_indices: Vec<usize>,
}

/// The single-precision build (`casadi_real` is `float`):
/// `CasadiQuadrotorF32::from_array(&f32_params.to_array())`.
pub type CasadiQuadrotorF32 = CasadiQuadrotor<f32>;

fn expect_shape<T: Real>(
    function: &Function<T>,
    index: usize,
    rows: usize,
    cols: usize,
) -> Result<Sparsity, CasadiError> {
    let name = function.name();
    let pattern = function
        .sparsity_out(index)
        .ok_or_else(|| CasadiError::BadMetadata {
            function: name,
            message: format!("no output {index}"),
        })?;
    if (pattern.rows(), pattern.cols()) != (rows, cols) {
        return Err(CasadiError::BadMetadata {
            function: name,
            message: format!(
                "output {index} is {}x{}, expected {rows}x{cols}",
                pattern.rows(),
                pattern.cols()
            ),
        });
    }
    Ok(pattern.clone())
}

fn expect_same<T: Real>(
    function: &Function<T>,
    index: usize,
    pattern: &Sparsity,
) -> Result<(), CasadiError> {
    if function.sparsity_out(index) == Some(pattern) {
        Ok(())
    } else {
        Err(CasadiError::BadMetadata {
            function: function.name(),
            message: format!("output {index} has another pattern than in quadrotor_jacobians"),
        })
    }
}

impl CasadiQuadrotor {
    /// [`Self::from_array`] of the parameters, in `f64`.
    ///
    /// # Errors
    /// When the C code's metadata is not the quadrotor's.
    pub fn new(params: &QuadrotorParams) -> Result<Self, CasadiError> {
        Self::from_array(&params.to_array())
    }
}

impl<T: Library> CasadiQuadrotor<T> {
    /// Loads the three C functions and checks their shapes: `xdot` dense
    /// 12x1, `A` 12x12 and `B` 12x4 with the same patterns in both Jacobian
    /// functions; `params` in the order of `QuadrotorParams::to_array`.
    ///
    /// # Errors
    /// When the C code's metadata is not the quadrotor's.
    pub fn from_array(params: &[T; NP]) -> Result<Self, CasadiError> {
        let dynamics = Function::new(T::DYNAMICS)?;
        let jacobians = Function::new(T::JACOBIANS)?;
        let dynamics_and_jacobians = Function::new(T::DYNAMICS_AND_JACOBIANS)?;
        for function in [&dynamics, &jacobians, &dynamics_and_jacobians] {
            for (i, len) in [NX, NU, NP].into_iter().enumerate() {
                if function.sparsity_in(i) != Some(&Sparsity::dense(len, 1)) {
                    return Err(CasadiError::BadMetadata {
                        function: function.name(),
                        message: format!("input {i} is not a dense {len}-vector"),
                    });
                }
            }
        }
        for function in [&dynamics, &dynamics_and_jacobians] {
            if !expect_shape(function, 0, NX, 1)?.is_dense() {
                return Err(CasadiError::BadMetadata {
                    function: function.name(),
                    message: "xdot is not dense".into(),
                });
            }
        }
        let a_pattern = expect_shape(&jacobians, 0, NX, NX)?;
        let b_pattern = expect_shape(&jacobians, 1, NX, NU)?;
        expect_same(&dynamics_and_jacobians, 1, &a_pattern)?;
        expect_same(&dynamics_and_jacobians, 2, &b_pattern)?;
        Ok(Self {
            params: *params,
            dynamics,
            jacobians,
            dynamics_and_jacobians,
            a_nonzeros: vec![T::default(); a_pattern.nnz()],
            b_nonzeros: vec![T::default(); b_pattern.nnz()],
            a_indices: a_pattern.dense_indices(),
            b_indices: b_pattern.dense_indices(),
            a_pattern,
            b_pattern,
        })
    }

    /// Pattern of `A` (structural non-zeros CasADi computes).
    #[must_use]
    pub const fn a_pattern(&self) -> &Sparsity {
        &self.a_pattern
    }

    /// Pattern of `B`.
    #[must_use]
    pub const fn b_pattern(&self) -> &Sparsity {
        &self.b_pattern
    }

    /// `x_dot = f(x, u)`.
    ///
    /// # Errors
    /// When the C code reports a failure.
    pub fn dynamics(&mut self, x: &[T; NX], u: &[T; NU]) -> Result<[T; NX], CasadiError> {
        let mut xdot = [T::default(); NX];
        self.dynamics
            .call(&[x, u, &self.params], &mut [&mut xdot])?;
        Ok(xdot)
    }

    /// The structural non-zeros of `A` and `B`, column-major, as CasADi writes them.
    ///
    /// # Errors
    /// When the C code reports a failure.
    pub fn jacobian_nonzeros(
        &mut self,
        x: &[T; NX],
        u: &[T; NU],
    ) -> Result<(&[T], &[T]), CasadiError> {
        self.jacobians.call(
            &[x, u, &self.params],
            &mut [&mut self.a_nonzeros, &mut self.b_nonzeros],
        )?;
        Ok((&self.a_nonzeros, &self.b_nonzeros))
    }

    /// `(A, B)`, dense column-major: `A[row + 12 * col]`.
    ///
    /// # Errors
    /// When the C code reports a failure.
    pub fn jacobians(
        &mut self,
        x: &[T; NX],
        u: &[T; NU],
    ) -> Result<([T; NX * NX], [T; NX * NU]), CasadiError> {
        self.jacobian_nonzeros(x, u)?;
        Ok(self.dense_jacobians())
    }

    /// `x_dot` and the structural non-zeros of `A` and `B` in one call.
    ///
    /// # Errors
    /// When the C code reports a failure.
    #[allow(
        clippy::type_complexity,
        reason = "the nonzero form of the generated Rust's return type"
    )]
    pub fn dynamics_and_jacobian_nonzeros(
        &mut self,
        x: &[T; NX],
        u: &[T; NU],
    ) -> Result<([T; NX], &[T], &[T]), CasadiError> {
        let mut xdot = [T::default(); NX];
        self.dynamics_and_jacobians.call(
            &[x, u, &self.params],
            &mut [&mut xdot, &mut self.a_nonzeros, &mut self.b_nonzeros],
        )?;
        Ok((xdot, &self.a_nonzeros, &self.b_nonzeros))
    }

    /// `(x_dot, A, B)`, `A` and `B` dense column-major.
    ///
    /// # Errors
    /// When the C code reports a failure.
    #[allow(
        clippy::type_complexity,
        reason = "the generated Rust's own return type"
    )]
    pub fn dynamics_and_jacobians(
        &mut self,
        x: &[T; NX],
        u: &[T; NU],
    ) -> Result<([T; NX], [T; NX * NX], [T; NX * NU]), CasadiError> {
        let (xdot, _, _) = self.dynamics_and_jacobian_nonzeros(x, u)?;
        let (a, b) = self.dense_jacobians();
        Ok((xdot, a, b))
    }

    fn dense_jacobians(&self) -> ([T; NX * NX], [T; NX * NU]) {
        let (mut a, mut b) = ([T::default(); NX * NX], [T::default(); NX * NU]);
        scatter(&self.a_indices, &self.a_nonzeros, &mut a);
        scatter(&self.b_indices, &self.b_nonzeros, &mut b);
        (a, b)
    }
}

/// Writes `nonzeros` at `indices` of the all-zero, column-major `dense`.
pub(crate) fn scatter<T: Copy>(indices: &[usize], nonzeros: &[T], dense: &mut [T]) {
    for (&index, &value) in indices.iter().zip(nonzeros) {
        dense[index] = value;
    }
}
