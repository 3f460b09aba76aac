//! The quadrotor's RK4 step derived in CasADi (`casadi/quadrotor_step.c`,
//! written by `codegen/export_c.py`: `dynamics` composed at the four stages
//! and differentiated by CasADi's `jacobian`), with the signatures of the
//! generated Rust's `step` and `step_and_jacobians`; parameters fixed at
//! construction.

use drone_dynamics::{QuadrotorParams, state};

use crate::casadi::{self, CasadiError, Function};
use crate::casadi_quadrotor::scatter;
use crate::sparsity::Sparsity;

const NX: usize = state::LEN;
const NU: usize = 4;
const NP: usize = QuadrotorParams::LEN;

/// CasADi's C of `quadrotor_step(x, u, params, dt) -> x_next` and
/// `quadrotor_step_and_jacobians(...) -> (x_next, F, G)`.
///
/// CasADi writes only the structural non-zeros of `F` and `G`;
/// [`Self::step_and_jacobian_nonzeros`] returns them so (the benchmarks
/// time that form), [`Self::step_and_jacobians`] scatters them into dense
/// column-major arrays like the generated Rust's.
#[derive(Debug)]
pub struct CasadiStep {
    params: [f64; NP],
    step: Function,
    step_and_jacobians: Function,
    f_nonzeros: Vec<f64>,
    g_nonzeros: Vec<f64>,
    f_indices: Vec<usize>,
    g_indices: Vec<usize>,
}

impl CasadiStep {
    /// Loads both C functions and checks their shapes: inputs dense `x`,
    /// `u`, `params`, `dt`; `x_next` dense, `F` 12x12, `G` 12x4.
    ///
    /// # Errors
    /// When the C code's metadata is not the quadrotor's step.
    pub fn new(params: &QuadrotorParams) -> Result<Self, CasadiError> {
        let step = Function::new(casadi::QUADROTOR_STEP)?;
        let step_and_jacobians = Function::new(casadi::QUADROTOR_STEP_AND_JACOBIANS)?;
        let bad = |function: &Function, message: String| CasadiError::BadMetadata {
            function: function.name(),
            message,
        };
        for function in [&step, &step_and_jacobians] {
            for (i, len) in [NX, NU, NP, 1].into_iter().enumerate() {
                if function.sparsity_in(i) != Some(&Sparsity::dense(len, 1)) {
                    return Err(bad(
                        function,
                        format!("input {i} is not a dense {len}-vector"),
                    ));
                }
            }
            if function.sparsity_out(0) != Some(&Sparsity::dense(NX, 1)) {
                return Err(bad(function, "x_next is not a dense 12-vector".into()));
            }
        }
        let shape = |index: usize, cols: usize| {
            step_and_jacobians
                .sparsity_out(index)
                .filter(|pattern| (pattern.rows(), pattern.cols()) == (NX, cols))
                .cloned()
                .ok_or_else(|| {
                    bad(
                        &step_and_jacobians,
                        format!("output {index} is not 12x{cols}"),
                    )
                })
        };
        let (f_pattern, g_pattern) = (shape(1, NX)?, shape(2, NU)?);
        Ok(Self {
            params: params.to_array(),
            f_nonzeros: vec![0.0; f_pattern.nnz()],
            g_nonzeros: vec![0.0; g_pattern.nnz()],
            f_indices: f_pattern.dense_indices(),
            g_indices: g_pattern.dense_indices(),
            step,
            step_and_jacobians,
        })
    }

    /// `x_next` of one step of length `dt`.
    ///
    /// # Errors
    /// When the C code reports a failure.
    pub fn step(
        &mut self,
        x: &[f64; NX],
        u: &[f64; NU],
        dt: f64,
    ) -> Result<[f64; NX], CasadiError> {
        let mut x_next = [0.0; NX];
        self.step
            .call(&[x, u, &self.params, &[dt]], &mut [&mut x_next])?;
        Ok(x_next)
    }

    /// `x_next` and the structural non-zeros of `F` and `G`, column-major,
    /// as CasADi writes them.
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
        self.step_and_jacobians.call(
            &[x, u, &self.params, &[dt]],
            &mut [&mut x_next, &mut self.f_nonzeros, &mut self.g_nonzeros],
        )?;
        Ok((x_next, &self.f_nonzeros, &self.g_nonzeros))
    }

    /// `(x_next, F, G)`, `F` and `G` dense column-major (`F[row + 12 * col]`).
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
        scatter(&self.f_indices, &self.f_nonzeros, &mut f);
        scatter(&self.g_indices, &self.g_nonzeros, &mut g);
        Ok((x_next, f, g))
    }
}
