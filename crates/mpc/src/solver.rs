//! The per-period part of the hover MPC, `no_std`: TinyMPC's solver and its
//! input box built from a [`SolverDesign`] (what the design in `f64`,
//! `HoverMpc::new` with the feature `std`, hands to the flight code), and
//! one warm-started solve.

use nalgebra_tinympc::{SMatrix, SVector};
use tinympc_rs::policy::FixedPolicy;
use tinympc_rs::project::{Box as InputBox, time::Fixed};
use tinympc_rs::{Constraint, Solver, TerminationReason};

/// Prediction horizon, in controller periods: the states `x_0 .. x_24`, the
/// inputs `u_0 .. u_23`. At the default 200 Hz that is 0.12 s: longer than
/// the rotor-speed transients the box cuts (a step's first tenth of a second)
/// so that the plan sees a saturation end, short enough that one solve stays
/// far below the period; beyond it the terminal cost is the LQR's cost-to-go,
/// so the slow position modes need no long horizon.
pub const HORIZON: usize = 25;

/// Inputs in the horizon (TinyMPC: one fewer than states).
const INPUT_HORIZON: usize = HORIZON - 1;

type Mpc<const NU: usize> = Solver<f32, FixedPolicy<f32, 12, NU>, 12, NU, HORIZON, INPUT_HORIZON>;
type BoxConstraint<const NU: usize> = Constraint<f32, Fixed<InputBox<f32, NU>>, NU, INPUT_HORIZON>;

/// What a solve needs, in TinyMPC's `f32`: the hover model, the costs, the
/// ADMM settings and the input box, all about the hover trim (`dx`, `du`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverDesign<const NU: usize = 4> {
    /// `A = d x_next / dx` at the trim, `a[col][row]`.
    pub a: [[f32; 12]; 12],
    /// `B = d x_next / du` at the trim, `b[col][row]`, per rev/s.
    pub b: [[f32; 12]; NU],
    /// The state cost's diagonal as TinyMPC takes it: `Q - rho I`, as
    /// TinyMPC adds `rho I` and the state has no constraint.
    pub q: [f32; 12],
    /// The input cost's diagonal `R`, (rev/s)^-2.
    pub r: [f32; NU],
    /// ADMM penalty `rho`.
    pub rho: f32,
    /// Value iterations of the Riccati equation for TinyMPC's cached LQR.
    pub riccati_iterations: usize,
    /// The box `lower <= du <= upper`, rev/s about the trim's speeds.
    pub lower: [f32; NU],
    /// See `lower`.
    pub upper: [f32; NU],
    /// ADMM iterations per solve, at most.
    pub max_iterations: usize,
    /// Primal and dual residual tolerance, rev/s.
    pub tolerance: f32,
}

/// One solve's outcome.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solve<const NU: usize = 4> {
    /// The plan's first input, rev/s about the trim (before any clamping).
    pub du: [f32; NU],
    /// ADMM iterations it took.
    pub iterations: usize,
    /// Whether it met the tolerances before the iteration limit.
    pub converged: bool,
}

/// TinyMPC on a [`SolverDesign`], its box's slack and dual variables kept
/// between solves (each solve is warm-started from the last).
pub struct HoverSolver<const NU: usize = 4> {
    solver: Mpc<NU>,
    input_box: [BoxConstraint<NU>; 1],
}

impl<const NU: usize> HoverSolver<NU> {
    /// Caches the LQR of the design (`riccati_iterations` value iterations
    /// in `f32`) and sets up the box.
    ///
    /// # Errors
    ///
    /// TinyMPC's refusal of the cached LQR (not invertible or not finite).
    pub fn new(design: &SolverDesign<NU>) -> Result<Self, tinympc_rs::Error> {
        let a = SMatrix::<f32, 12, 12>::from(design.a);
        let b = SMatrix::<f32, 12, NU>::from(design.b);
        let q = SMatrix::<f32, 12, 12>::from_diagonal(&SVector::from(design.q));
        let r = SMatrix::<f32, NU, NU>::from_diagonal(&SVector::from(design.r));
        let policy = FixedPolicy::new(
            design.rho,
            design.riccati_iterations,
            &a,
            &b,
            &q,
            &r,
            &SMatrix::zeros(),
        )?;
        let mut solver = Mpc::new(a, b, policy);
        solver.config.max_iter = design.max_iterations;
        solver.config.prim_tol = design.tolerance;
        solver.config.dual_tol = design.tolerance;
        let bounds = InputBox {
            lower: SVector::from(design.lower),
            upper: SVector::from(design.upper),
        };
        Ok(Self {
            solver,
            input_box: [Constraint::new(Fixed::new(bounds))],
        })
    }

    /// One solve from the deviation `dx` from the trim.
    pub fn solve(&mut self, dx: [f32; 12]) -> Solve<NU> {
        let solution = self.solver.solve(
            SVector::from(dx),
            None,
            None,
            None::<&mut [Constraint<f32, (), 12, HORIZON>]>,
            Some(&mut self.input_box),
        );
        Solve {
            du: solution.u_now().into(),
            iterations: solution.iterations,
            converged: solution.reason != TerminationReason::MaxIters,
        }
    }
}
