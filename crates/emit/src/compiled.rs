//! The compiled form of one IR function, built once by the driver
//! ([`crate::emit_with`], [`crate::symbolic()`]) and read by every printer:
//! the lowered program, what the middle end made of it (the per-call part,
//! the parameter-only part and the lane-wise order of the per-call part),
//! each as statements ([`crate::lower`]), and the local name of every value
//! of each.
//!
//! ```text
//! ir::Function --opt::from_function--> Program --opt::optimize--> Split --lower--> Compiled
//! ```

use proc_macro2::Ident;

use crate::ir::Function;
use crate::lower::{Form, Lowered, lower};
use crate::names::{input_entries, output_positions, per_call_names, prepare_names};
use crate::opt::{self, NodeMap, Program};

/// How much of the middle end [`crate::emit_with`] runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Optimization {
    /// The IR's instructions as they are (dead values dropped): the emitted
    /// code computes exactly what [`crate::evaluate`] computes.
    None,
    /// The exact passes only (clean-up, hoisting): the same bits as
    /// [`crate::evaluate`], less work per call.
    Exact,
    /// Every pass, reciprocals, `tan` as `sin / cos` and regrouped products
    /// included: a few ulp from [`crate::evaluate`] (see the `opt` module's
    /// accuracy notes).
    #[default]
    Full,
}

/// A program, its statements and the local name of each of its nodes.
pub(crate) struct Named {
    pub(crate) program: Program,
    /// The program as statements ([`crate::lower`]).
    pub(crate) lowered: Lowered,
    /// The local of node `id` (for the live nodes, distinct).
    pub(crate) locals: NodeMap<Ident>,
}

impl Named {
    /// `program` lowered to `form`, its nodes named by `name`
    /// ([`crate::names`]).
    fn new(program: Program, form: Form, name: impl FnOnce(&Program) -> NodeMap<Ident>) -> Self {
        let lowered = lower(&program, form);
        let locals = name(&program);
        Named {
            program,
            lowered,
            locals,
        }
    }
}

/// How the per-call functions hand back their outputs, decided once per
/// function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Outputs {
    /// Every output dense: returned as array literals of the values.
    Returned,
    /// Some output has structural zeros: the result zeroed first, each
    /// non-zero stored right after the statement computing it (as the
    /// `_into` form, which only this layout has, stores it into the
    /// caller's arrays), so that no value stays live to the end; and the
    /// batched sines and cosines inlined, the code after them being long.
    Stored,
}

impl Outputs {
    /// The form the per-call program is lowered to.
    fn form(self) -> Form {
        match self {
            Outputs::Returned => Form::Returned,
            Outputs::Stored => Form::Stored,
        }
    }
}

/// One IR function, compiled.
pub(crate) struct Compiled<'a> {
    pub(crate) function: &'a Function,
    /// How its outputs are handed back.
    pub(crate) outputs: Outputs,
    /// What the per-call function computes: without optimization the
    /// lowered program, else the split's per-call part (its inputs the
    /// function's, then the prepared values).
    pub(crate) per_call: Named,
    /// What the middle end did, `None` without optimization.
    pub(crate) optimized: Option<Optimized>,
}

/// The split of an optimized function.
pub(crate) struct Optimized {
    /// The parameter-only part (empty when nothing is parameter-only), its
    /// inputs the function's parameter inputs `parameter_inputs`.
    pub(crate) prepare: Named,
    /// For each input of `prepare`, the index of that input in the
    /// function; empty when nothing is prepared.
    pub(crate) parameter_inputs: Vec<usize>,
    /// The number of prepared values.
    pub(crate) prepared_len: usize,
    /// The index of the prepared values among `per_call`'s inputs.
    pub(crate) prepared_input: usize,
    /// The per-call part in the lane-wise order
    /// ([`opt::schedule_for_lanes`]), with the same names for the same
    /// values; `None` when nothing is prepared (no lane-wise function).
    pub(crate) lanes: Option<Named>,
}

impl Optimized {
    /// Whether the function has parameter-only work, hoisted into a
    /// prepare step.
    pub(crate) fn is_split(&self) -> bool {
        !self.parameter_inputs.is_empty()
    }
}

impl<'a> Compiled<'a> {
    /// Lowers `function`, runs the middle end as `optimization` says, and
    /// names every value.
    pub(crate) fn new(function: &'a Function, optimization: Optimization) -> Self {
        let program = opt::from_function(function);
        let entries = input_entries(function);
        let positions = output_positions(function);
        let outputs = if function
            .outputs
            .iter()
            .any(|output| output.nonzeros.len() < output.len())
        {
            Outputs::Stored
        } else {
            Outputs::Returned
        };
        let options = match optimization {
            Optimization::None => {
                let per_call = Named::new(program, outputs.form(), |program| {
                    per_call_names(program, &entries, &positions, None).0
                });
                return Compiled {
                    function,
                    outputs,
                    per_call,
                    optimized: None,
                };
            }
            Optimization::Exact => opt::Options::exact(),
            Optimization::Full => opt::Options::default(),
        };
        let split = opt::optimize(&program, &options);
        let prepared_input = split.prepared_input();
        // The per-call part names the prepared values by the outputs they
        // feed; `prepare` computes them under the same names.
        let mut prepared = None;
        let per_call = Named::new(split.per_call, outputs.form(), |program| {
            let (locals, names) =
                per_call_names(program, &entries, &positions, Some(prepared_input));
            prepared = Some(names);
            locals
        });
        let lanes = (!split.parameter_inputs.is_empty()).then(|| {
            Named::new(
                opt::schedule_for_lanes(&per_call.program),
                Form::Lanes,
                |program| per_call_names(program, &entries, &positions, Some(prepared_input)).0,
            )
        });
        let prepare_entries: Vec<Vec<String>> = split
            .parameter_inputs
            .iter()
            .map(|&i| entries[i].clone())
            .collect();
        let prepared = prepared.expect("compiled: the per-call part is named");
        let prepare = Named::new(split.prepare, Form::Returned, |program| {
            prepare_names(program, &prepare_entries, &prepared)
        });
        Compiled {
            function,
            outputs,
            per_call,
            optimized: Some(Optimized {
                prepare,
                parameter_inputs: split.parameter_inputs,
                prepared_len: split.prepared_len,
                prepared_input,
                lanes,
            }),
        }
    }

    /// The indices of the inputs the per-call function takes, in signature
    /// order: all but the prepared parameter inputs.
    pub(crate) fn per_call_inputs(&self) -> Vec<usize> {
        let prepared: &[usize] = self
            .optimized
            .as_ref()
            .map_or(&[], |optimized| &optimized.parameter_inputs);
        (0..self.function.inputs.len())
            .filter(|i| !prepared.contains(i))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;

    const EXAMPLE: &str = include_str!("../tests/fixtures/example.json");

    fn distinct_live_locals(named: &Named) -> bool {
        let live: Vec<String> = named
            .program
            .nodes()
            .ids()
            .filter(|&id| named.lowered.live[id])
            .map(|id| named.locals[id].to_string())
            .collect();
        live.iter().collect::<BTreeSet<_>>().len() == live.len()
    }

    #[test]
    fn without_optimization_the_lowered_program_is_the_per_call_one() {
        let ir = crate::parse(EXAMPLE, "example.json").expect("the fixture is valid");
        let function = ir.function("readme").expect("the fixture has readme");
        let compiled = Compiled::new(function, Optimization::None);
        assert!(compiled.optimized.is_none());
        assert_eq!(compiled.per_call.program, opt::from_function(function));
        assert_eq!(compiled.per_call_inputs(), [0]);
        assert_eq!(compiled.outputs, Outputs::Returned);
        assert!(distinct_live_locals(&compiled.per_call));
    }

    #[test]
    fn a_parameter_input_is_prepared_and_lane_wise_named_alike() {
        let ir = crate::parse(EXAMPLE, "example.json").expect("the fixture is valid");
        let function = ir.function("all_ops").expect("the fixture has all_ops");
        let compiled = Compiled::new(function, Optimization::Full);
        let optimized = compiled.optimized.as_ref().expect("optimized");
        assert!(optimized.is_split());
        assert_eq!(optimized.parameter_inputs, [1]);
        assert_eq!(compiled.per_call_inputs(), [0, 2]);
        assert_eq!(optimized.prepared_input, function.inputs.len());
        assert_eq!(compiled.outputs, Outputs::Stored);
        let lanes = optimized.lanes.as_ref().expect("a lane-wise program");
        for named in [&compiled.per_call, &optimized.prepare, lanes] {
            assert!(distinct_live_locals(named));
        }
        // The same values under the same names, in either order.
        let names = |named: &Named| -> BTreeSet<String> {
            named
                .program
                .nodes()
                .ids()
                .filter(|&id| named.lowered.live[id])
                .map(|id| named.locals[id].to_string())
                .collect()
        };
        assert_eq!(names(&compiled.per_call), names(lanes));
        // `prepare` returns each prepared value under the name the per-call
        // part reads it by.
        let per_call = &compiled.per_call;
        let mut read: Vec<(usize, String)> = per_call
            .program
            .nodes()
            .iter_enumerated()
            .filter_map(|(id, node)| match *node {
                opt::Node::Input { input, index } if input == optimized.prepared_input => {
                    Some((index, per_call.locals[id].to_string()))
                }
                _ => None,
            })
            .collect();
        read.sort();
        let prepare = &optimized.prepare;
        let returned: Vec<(usize, String)> = prepare.program.outputs()[0]
            .iter()
            .enumerate()
            .map(|(index, &id)| (index, prepare.locals[id].to_string()))
            .collect();
        assert!(!read.is_empty());
        assert_eq!(read, returned);
    }
}
