//! The optimizing middle end: passes over an SSA [`Program`] between the
//! IR and the printer, self-contained (its own node type, its own reference
//! evaluator).
//!
//! ```text
//! ir::Function --from_function--> Program --optimize--> Split { prepare, per_call }
//! ```
//!
//! - [`from_function`] lowers an IR function exactly as the printer computes
//!   it (`sq` as `a * a`, `twice` as `2.0 * a`, ...): the unoptimized
//!   program evaluates ([`eval`]) bit for bit like the emitted code.
//! - [`cleanup`]: constant folding, exact identities (`a - (-b)`, `-(-a)`,
//!   `a * 1`, `a * -1`, `(-a) * (-b)`, `a + (-b)`, ...), exact divisions
//!   by powers of two as products, hash-consing (`+`, `*` commuted into one
//!   order), dead values removed. Exact.
//! - [`tan_to_sin_cos`]: `tan(a)` as `sin(a) / cos(a)`; [`sin_cos_pairs`]
//!   tells the printer which sines and cosines share an argument.
//! - [`reciprocals`]: divisions by a shared or per-model divisor as products
//!   with one reciprocal.
//! - [`negations_into_factors`]: `-(a * b)` as `(-a) * b` for a constant
//!   or per-model `a`, so the negation folds or is prepared. Exact.
//! - [`reassociate_products`]: a per-call value scaled by several per-model
//!   factors scaled once by their product (`(k * s) * c` as `s * (k * c)`,
//!   `-(a * x)` as `x * (-a)`), in a form that depends on the expression
//!   alone. Once, after the others.
//! - [`distribute_scales`]: a per-model scale of a sum that only it reads
//!   multiplied into the sum's terms (`s*(a*x + b*y)` as `(s*a)*x +
//!   (s*b)*y`, the products `s*a` prepared), where that costs no term a
//!   multiplication; before each sweep of the common factors.
//! - [`common_factors`]: a per-call factor shared by terms of a sum taken
//!   out (`p + s*t*q + c*t*r` as `p + t*(s*q + c*r)`), seeing through the
//!   squares of per-call values (`a*n^2 + b*n*v` as `n*(a*n + b*v)`, the
//!   Horner form of the rotor polynomials), sweep after sweep while that
//!   saves work, the products reassociated again after each.
//! - [`split`]: parameter hoisting into a [`Split`], whose prepare part runs
//!   once per model and whose per-call part reads the prepared values.
//!   Exact.
//! - [`schedule`]: the per-call values in depth-first order over the
//!   outputs, so that few values are live at a time. Exact.
//!   [`schedule_for_lanes`] is its one-sweep form, for the lane-wise
//!   functions.
//! - [`optimize`]: the first ones to a fixed point, then the reassociation,
//!   the common factors, then the split and the schedule. [`PASSES`] lists
//!   its rounding-changing passes in that order, [`Options`] says which run.
//!
//! A [`Program`] is checked once, where it is built ([`Program::new`]:
//! operands strictly earlier, ...); its ids ([`Id`]) then index it and the
//! per-node tables made for it ([`NodeMap`]) without further checks. Every
//! pass builds its result valid by construction (through the builder, or a
//! renumbering; debug builds check it, naming the pass), an id that names
//! no node stops it with a message naming the place and the id, and every
//! pass is deterministic: node order is the order of the old nodes, merging
//! uses a `BTreeMap`, no hash map's iteration order leaks out.
//!
//! # Accuracy
//!
//! The exact passes keep the unoptimized program's bits; the
//! rounding-changing ones ([`Options`]) stay within the budget stated in
//! [`accuracy`], the one text on it.
//!
//! # Property tests
//!
//! `cargo test -p dronegen-emit` runs each property on 256 random cases
//! (proptest's default): the equivalence properties here
//! (`opt::equivalence`) and the no-panic properties of
//! `tests/suite/opt_robustness.rs`. The long campaign is proptest's own switch:
//!
//! ```text
//! PROPTEST_CASES=100000 cargo test -p dronegen-emit --lib opt::equivalence
//! PROPTEST_CASES=100000 cargo test -p dronegen-emit --test opt_robustness
//! ```
//!
//! How long each takes is in `docs/performance.md` ("Property tests"). Both
//! need the bound (`enclose`), which the crate's tests compile with the
//! `verify` feature.

pub mod accuracy;
mod builder;
mod cleanup;
mod counts;
mod divisions;
#[cfg(any(test, feature = "verify"))]
mod enclose;
mod eval;
mod factor;
mod from_ir;
mod hoist;
mod ids;
mod negations;
mod program;
mod reassociate;
mod rounding;
mod schedule;
#[cfg(test)]
pub(crate) mod sexpr;
mod trig;

#[cfg(test)]
mod equivalence;

pub use accuracy::{
    Budget, DIVISION_BUDGET, PRODUCT_BUDGET, SUM_BUDGET, TANGENT_BUDGET, UNIT_ROUNDOFF,
};
pub use builder::prune;
pub use cleanup::cleanup;
pub use counts::Counts;
pub use divisions::reciprocals;
#[cfg(any(test, feature = "verify"))]
pub use enclose::{Enclosure, enclose};
pub use eval::{eval, eval_nodes};
pub use factor::{MAX_TERMS, common_factors, distribute_scales};
pub use from_ir::from_function;
pub use hoist::{Split, split};
pub use ids::{Id, NodeMap};
pub use negations::negations_into_factors;
pub use program::{BINARY_CALLS, InputKind, Node, Operands, Program, ProgramError, UNARY_CALLS};
pub use reassociate::{MAX_FACTORS, reassociate_products};
pub use rounding::{Rounding, rounded_inputs, rounding_bounds};
pub use schedule::{schedule, schedule_for_lanes};
pub use trig::{SinCosPair, sin_cos_pairs, tan_to_sin_cos};

/// A rounding-changing pass of [`optimize`] (the exact ones always run).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pass {
    /// `tan(a)` as `sin(a) / cos(a)` ([`tan_to_sin_cos`]).
    TanToSinCos,
    /// Divisions by shared or per-model divisors as products with one
    /// reciprocal ([`reciprocals`]).
    Reciprocals,
    /// The per-model factors of a product multiplied together once per
    /// model ([`reassociate_products`]).
    Reassociate,
    /// Per-call factors shared by terms of a sum taken out of them
    /// ([`common_factors`]), after per-model scales are distributed over
    /// their sums ([`distribute_scales`]).
    CommonFactors,
}

/// The rounding-changing passes in the order [`optimize`] runs them: the
/// tangents and the reciprocals in each round of the fixed point (with the
/// exact negations and clean-up), then the reassociation once, then the
/// common factors to their own fixed point. [`Options::default`] runs all
/// of them; adding them to [`Options::exact`] one by one in this order
/// gives the stages of the pipeline.
pub const PASSES: [Pass; 4] = [
    Pass::TanToSinCos,
    Pass::Reciprocals,
    Pass::Reassociate,
    Pass::CommonFactors,
];

impl Pass {
    /// A short name for reports: `tan as sin/cos`, `reciprocals`, ...
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Pass::TanToSinCos => "tan as sin/cos",
            Pass::Reciprocals => "reciprocals",
            Pass::Reassociate => "products reassociated",
            Pass::CommonFactors => "common factors",
        }
    }
}

/// Which rounding-changing passes [`optimize`] runs (the exact ones always
/// run).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// [`Pass::Reciprocals`].
    pub reciprocals: bool,
    /// [`Pass::TanToSinCos`].
    pub tan_to_sin_cos: bool,
    /// [`Pass::Reassociate`].
    pub reassociate: bool,
    /// [`Pass::CommonFactors`].
    pub common_factors: bool,
}

impl Options {
    /// Only the exact passes: the split computes the program's bits.
    #[must_use]
    pub const fn exact() -> Options {
        Options {
            reciprocals: false,
            tan_to_sin_cos: false,
            reassociate: false,
            common_factors: false,
        }
    }

    /// These options with `pass` switched on.
    #[must_use]
    pub const fn with(self, pass: Pass) -> Options {
        match pass {
            Pass::TanToSinCos => Options {
                tan_to_sin_cos: true,
                ..self
            },
            Pass::Reciprocals => Options {
                reciprocals: true,
                ..self
            },
            Pass::Reassociate => Options {
                reassociate: true,
                ..self
            },
            Pass::CommonFactors => Options {
                common_factors: true,
                ..self
            },
        }
    }

    /// Whether `pass` runs.
    #[must_use]
    pub const fn runs(self, pass: Pass) -> bool {
        match pass {
            Pass::TanToSinCos => self.tan_to_sin_cos,
            Pass::Reciprocals => self.reciprocals,
            Pass::Reassociate => self.reassociate,
            Pass::CommonFactors => self.common_factors,
        }
    }
}

impl Default for Options {
    /// Every pass of [`PASSES`].
    fn default() -> Options {
        PASSES
            .iter()
            .fold(Options::exact(), |options, &pass| options.with(pass))
    }
}

/// At most this many rounds of the passes; they reach their fixed point in
/// two or three.
const MAX_ROUNDS: usize = 16;

/// Runs the passes on `program` to a fixed point and splits the result. The
/// same program and options always give the same split.
#[must_use]
pub fn optimize(program: &Program, options: &Options) -> Split {
    let mut current = cleanup(program);
    for _ in 0..MAX_ROUNDS {
        let mut next = current.clone();
        if options.runs(Pass::TanToSinCos) {
            next = tan_to_sin_cos(&next);
        }
        if options.runs(Pass::Reciprocals) {
            next = reciprocals(&next);
        }
        next = negations_into_factors(&next);
        next = cleanup(&next);
        if next == current {
            break;
        }
        current = next;
    }
    if options.runs(Pass::Reassociate) {
        current = cleanup(&negations_into_factors(&cleanup(&reassociate_products(
            &current,
        ))));
    }
    if options.runs(Pass::CommonFactors) {
        // Taking factors out leaves new scaled products, whose canonical
        // form may share factors again.
        for _ in 0..MAX_ROUNDS {
            let mut next = common_factors(&distribute_scales(&current));
            if options.runs(Pass::Reassociate) {
                next = cleanup(&reassociate_products(&next));
            }
            if next == current {
                break;
            }
            current = next;
        }
    }
    let mut split = split(&current);
    split.per_call = schedule(&split.per_call);
    split
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::sexpr::Notation;

    /// `tan(x) / m + x / cos(x)` and `x / 2`, m a parameter.
    fn example() -> Program {
        Notation::new("(x) (param m)").program("(out (+ (/ (tan x) m) (/ x (cos x))) (/ x 2))")
    }

    #[test]
    fn the_pipeline_leaves_no_division_and_no_tangent() {
        let split = optimize(&example(), &Options::default());
        let counts = Counts::of(&split.per_call);
        assert_eq!(counts.get("div"), 0, "{counts}");
        assert_eq!(counts.get("tan"), 0, "{counts}");
        assert_eq!((counts.get("sin"), counts.get("cos")), (1, 1), "{counts}");
        // 1 / m is prepared; 1 / cos(x) serves tan and x / cos(x).
        assert_eq!(split.prepared_len, 1);
        assert_eq!(Counts::of(&split.prepare).to_string(), "total 1: recip 1");
        assert_eq!(sin_cos_pairs(&split.per_call).len(), 1);
    }

    #[test]
    fn exact_options_keep_divisions_and_tangents() {
        let split = optimize(&example(), &Options::exact());
        let counts = Counts::of(&split.per_call);
        assert_eq!(counts.get("div"), 2, "{counts}");
        assert_eq!(counts.get("tan"), 1, "{counts}");
        // x / 2 is x * 0.5 either way.
        assert_eq!(counts.get("mul"), 1, "{counts}");
    }

    #[test]
    fn the_default_runs_every_pass_and_exact_none() {
        for pass in PASSES {
            assert!(Options::default().runs(pass), "{pass:?}");
            assert!(!Options::exact().runs(pass), "{pass:?}");
        }
    }

    #[test]
    fn optimizing_is_deterministic_and_idempotent() {
        let once = optimize(&example(), &Options::default());
        assert_eq!(once, optimize(&example(), &Options::default()));
        let again = optimize(&once.per_call, &Options::default());
        assert_eq!(again.per_call.nodes().len(), once.per_call.nodes().len());
    }
}
