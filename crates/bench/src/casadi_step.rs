//! CasADi's C code of the RK4 step with its Jacobians,
//! `quadrotor_step_and_jacobians(x, u, params, dt) -> (x_next, F, G)`: the
//! CasADi-derived step (`codegen/discrete.py`) compiled by a C compiler,
//! beside the generated Rust of the same algorithm.

use drone_dynamics::{QuadrotorParams, state};

use crate::casadi::{self, CasadiError, Function};
use crate::sparsity::Sparsity;

const NX: usize = state::LEN;
const NU: usize = 4;
const NP: usize = QuadrotorParams::LEN;

/// The step function, its parameters fixed, its `F` and `G` buffers owned.
#[derive(Debug)]
pub struct CasadiStep {
    params: [f64; NP],
    function: Function,
    f_pattern: Sparsity,
    g_pattern: Sparsity,
    f_nonzeros: Vec<f64>,
    g_nonzeros: Vec<f64>,
}

impl CasadiStep {
    /// Loads the C function and checks its shapes: inputs dense 12, 4, 17, 1;
    /// `x_next` dense 12x1, `F` 12x12, `G` 12x4.
    ///
    /// # Errors
    /// When the C code's metadata is not the quadrotor step's.
    pub fn new(params: &QuadrotorParams) -> Result<Self, CasadiError> {
        let function = Function::new(casadi::QUADROTOR_STEP_AND_JACOBIANS)?;
        let bad = |message: String| CasadiError::BadMetadata {
            function: function.name(),
            message,
        };
        for (i, len) in [NX, NU, NP, 1].into_iter().enumerate() {
            if function.sparsity_in(i) != Some(&Sparsity::dense(len, 1)) {
                return Err(bad(format!("input {i} is not a dense {len}-vector")));
            }
        }
        let output = |i: usize, rows: usize, cols: usize| {
            function
                .sparsity_out(i)
                .filter(|p| (p.rows(), p.cols()) == (rows, cols))
                .cloned()
                .ok_or_else(|| bad(format!("output {i} is not {rows}x{cols}")))
        };
        if !output(0, NX, 1)?.is_dense() {
            return Err(bad("x_next is not dense".into()));
        }
        let f_pattern = output(1, NX, NX)?;
        let g_pattern = output(2, NX, NU)?;
        Ok(Self {
            params: params.to_array(),
            f_nonzeros: vec![0.0; f_pattern.nnz()],
            g_nonzeros: vec![0.0; g_pattern.nnz()],
            function,
            f_pattern,
            g_pattern,
        })
    }

    /// `x_next` and the structural non-zeros of `F` and `G`, as CasADi writes them.
    ///
    /// # Errors
    /// When the C code reports a failure.
    #[allow(
        clippy::type_complexity,
        reason = "the nonzero form of the generated Rust's return type"
    )]
    pub fn step_and_jacobian_nonzeros(
        &mut self,
        x: &[f64; NX],
        u: &[f64; NU],
        dt: f64,
    ) -> Result<([f64; NX], &[f64], &[f64]), CasadiError> {
        let mut x_next = [0.0; NX];
        self.function.call(
            &[x, u, &self.params, &[dt]],
            &mut [&mut x_next, &mut self.f_nonzeros, &mut self.g_nonzeros],
        )?;
        Ok((x_next, &self.f_nonzeros, &self.g_nonzeros))
    }

    /// `(x_next, F, G)`, `F` and `G` dense column-major.
    ///
    /// # Errors
    /// When the C code reports a failure.
    #[allow(
        clippy::type_complexity,
        reason = "the generated Rust's own return type"
    )]
    pub fn step_and_jacobians(
        &mut self,
        x: &[f64; NX],
        u: &[f64; NU],
        dt: f64,
    ) -> Result<([f64; NX], [f64; NX * NX], [f64; NX * NU]), CasadiError> {
        let (x_next, _, _) = self.step_and_jacobian_nonzeros(x, u, dt)?;
        let (mut f, mut g) = ([0.0; NX * NX], [0.0; NX * NU]);
        for (index, &value) in self.f_pattern.dense_indices().iter().zip(&self.f_nonzeros) {
            f[*index] = value;
        }
        for (index, &value) in self.g_pattern.dense_indices().iter().zip(&self.g_nonzeros) {
            g[*index] = value;
        }
        Ok((x_next, f, g))
    }
}
