//! The model types of the IR folder, printed with `quote`: for every IR
//! file whose `kind` has a model type (multirotor, rigid body), the struct
//! that holds its validated parameters and prepared values, its methods,
//! its [`Model`] impl (and [`Rotorcraft`] for a multirotor), the
//! `ParameterSet` impl of the parameter struct it owns, and the registry
//! of them all: `MODELS`, the enum `AnyModel` and `visit_model_type`.
//!
//! Everything here is read from the IR's `kind` (type, attitude, airframe,
//! twin, rotor table) and vectors, never from a model's name or a label.
//! A quaternion model whose twin is an Euler-angle model over the same
//! parameters takes the twin's parameter struct, so that both attitudes of
//! one airframe share one parameter set.
//!
//! [`Model`]: ../src/interface.rs
//! [`Rotorcraft`]: ../src/interface.rs

use std::collections::BTreeMap;

use dronegen_emit::Ir;
use dronegen_emit::ir::{KindType, Representation, Vector};
use dronegen_emit::{Scalar, camel_case};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// A model with a model type, and what its printing needs.
struct Entry<'a> {
    ir: &'a Ir,
    /// The model's type name (`HexXQuat`).
    ty: proc_macro2::Ident,
    /// The generated module (`hex_x_quat`).
    module: proc_macro2::Ident,
    state: &'a Vector,
    input: &'a Vector,
    params: &'a Vector,
    /// The model that owns the parameter struct (itself or its Euler twin).
    owner: &'a Ir,
}

fn dynamics_vectors(ir: &Ir) -> Option<[&Vector; 3]> {
    let dynamics = ir.function("dynamics")?;
    match dynamics.inputs() {
        [x, u, p] => Some([x.vector(), u.vector(), p.vector()]),
        _ => None,
    }
}

/// The models of `irs` with a model type, in file order, with their owners
/// checked: a twin exists, names this model back, flies the same airframe
/// with the other attitude, and takes the same input and parameters.
fn entries<'a>(irs: &[&'a Ir]) -> Result<Vec<Entry<'a>>, String> {
    let by_name: BTreeMap<&str, &Ir> = irs.iter().map(|ir| (ir.model(), *ir)).collect();
    let mut out = Vec::new();
    for ir in irs
        .iter()
        .copied()
        .filter(|ir| ir.kind().kind.has_dynamics())
    {
        let at = ir.file();
        let [state, input, params] = dynamics_vectors(ir)
            .ok_or_else(|| format!("{at}: `dynamics` does not take (x, u, params)"))?;
        let kind = ir.kind();
        let attitude = kind
            .attitude
            .as_ref()
            .ok_or_else(|| format!("{at}: no attitude"))?;
        let mut owner = ir;
        let needs_twin = attitude.representation == Representation::Quaternion
            || kind.kind == KindType::Multirotor;
        if needs_twin && kind.twin.is_none() {
            return Err(format!(
                "{at}: kind.twin is missing: a quaternion model names its Euler-angle twin (whose state its conversions map to), and a multirotor the model of its airframe with the other attitude"
            ));
        }
        if let Some(twin_name) = &kind.twin {
            let twin = by_name.get(twin_name.as_str()).copied().ok_or_else(|| {
                format!("{at}: kind.twin `{twin_name}` is not a model of the IR folder (or its airframe is not compiled)")
            })?;
            let twin_kind = twin.kind();
            let same = twin_kind.twin.as_deref() == Some(ir.model())
                && twin_kind.kind == kind.kind
                && twin_kind.airframe == kind.airframe
                && twin_kind.attitude.as_ref().map(|a| a.representation)
                    == Some(attitude.representation.other());
            let twin_vectors = dynamics_vectors(twin);
            let same_io = twin_vectors.is_some_and(|[_, u, p]| {
                u.labels() == input.labels()
                    && p.labels() == params.labels()
                    && p.defaults() == params.defaults()
            });
            if !(same && same_io) {
                return Err(format!(
                    "{at}: kind.twin `{twin_name}` must name this model back, fly the same airframe with the other attitude, and take the same input and parameters"
                ));
            }
            if attitude.representation == Representation::Quaternion {
                owner = twin;
            }
        }
        out.push(Entry {
            ir,
            ty: format_ident!("{}", camel_case(ir.model())),
            module: format_ident!("{}", ir.model()),
            state,
            input,
            params,
            owner,
        });
    }
    Ok(out)
}

fn ident(name: &str) -> proc_macro2::Ident {
    format_ident!("{name}")
}

fn usize_lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

fn f64_lit(x: f64) -> TokenStream {
    let text = format!("{x:?}");
    let lit: Literal = text.parse().expect("a finite f64 prints as a literal");
    if x < 0.0 {
        let positive: Literal = format!("{:?}", -x).parse().expect("literal");
        quote!(-#positive)
    } else {
        quote!(#lit)
    }
}

impl Entry<'_> {
    fn params_ty(&self) -> TokenStream {
        let owner = ident(self.owner.model());
        let [_, _, owner_params] =
            dynamics_vectors(self.owner).expect("the owner's dynamics were checked");
        let name = ident(&dronegen_emit::parameter_struct_name(
            self.owner,
            owner_params,
        ));
        quote!(#owner::#name)
    }

    fn representation(&self) -> Representation {
        self.ir
            .kind()
            .attitude
            .as_ref()
            .expect("checked")
            .representation
    }

    fn entries(&self) -> &[usize] {
        &self
            .ir
            .kind()
            .attitude
            .as_ref()
            .expect("checked")
            .state_entries
    }

    fn is_multirotor(&self) -> bool {
        self.ir.kind().kind == KindType::Multirotor
    }
}

/// The model types, their impls and the registry, for the crate root (`F64`)
/// or `crate::f32` (`F32`).
pub fn model_types(irs: &[&Ir], scalar: Scalar) -> Result<String, String> {
    let entries = entries(irs)?;
    let mut items = TokenStream::new();
    for entry in &entries {
        items.extend(model_type(entry, &entries, scalar));
    }
    items.extend(registry(&entries, scalar));
    let file: syn::File =
        syn::parse2(items).map_err(|e| format!("the model types do not parse: {e}"))?;
    Ok(format!(
        "// @generated by generated/build.rs from the IR folder's kinds; do not edit.\n\n{}",
        prettyplease::unparse(&file)
    ))
}

fn model_type(entry: &Entry<'_>, entries: &[Entry<'_>], scalar: Scalar) -> TokenStream {
    let Entry { ty, module, .. } = entry;
    let name = entry.ir.model();
    let params = entry.params_ty();
    let state = ident(entry.state.name());
    let input = ident(entry.input.name());
    let nx = quote!(#module::#state::LEN);
    let nu = quote!(#module::#input::LEN);
    let doc_lines = entry.ir.doc();
    let first_doc = format!(
        " The `{name}` model (`generated/ir/{name}.json`): validated parameters plus its generated functions."
    );
    let docs = doc_lines.iter().map(|line| {
        let line = format!(" {line}");
        quote!(#[doc = #line])
    });
    let entries_lit: Vec<Literal> = entry.entries().iter().map(|&e| usize_lit(e)).collect();
    let (check_state, rest, attitude) = match entry.representation() {
        Representation::Euler => {
            let theta = usize_lit(entry.entries()[1]);
            (
                quote!(model::check_euler_state(x, &#module::#state::LABELS, #theta)?;),
                quote!([0.0; #nx]),
                quote!(crate::kind::Attitude::Euler),
            )
        }
        Representation::Quaternion => {
            let q = &entries_lit;
            let w = usize_lit(entry.entries()[0]);
            (
                quote!(model::check_quaternion_state(x, &#module::#state::LABELS, [#(#q),*])?;),
                quote!({
                    let mut x = [0.0; #nx];
                    x[#w] = 1.0;
                    x
                }),
                quote!(crate::kind::Attitude::Quaternion),
            )
        }
    };
    let (check_input, model_type) = if entry.is_multirotor() {
        (
            quote!(model::check_speeds(u, &#module::#input::LABELS)),
            quote!(crate::kind::ModelType::Multirotor),
        )
    } else {
        (quote!(Ok(())), quote!(crate::kind::ModelType::RigidBody))
    };
    let single = match scalar {
        Scalar::F64 => quote!(crate::f32::#ty),
        Scalar::F32 => quote!(Self),
    };
    let conversions = attitude_conversions(entry, entries);
    let sparsity = jacobian_sparsity(entry);
    let (tangents, na, width) = step_tangents(entry, scalar);
    let mut out = quote! {
        #[doc = #first_doc]
        #[doc = ""]
        #(#docs)*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct #ty {
            params: #params,
            values: [Real; #module::params::LEN],
            // The parameter-only work of each function, done once by `new`.
            dynamics: [Real; #module::DYNAMICS_PREPARED_LEN],
            jacobians: [Real; #module::JACOBIANS_PREPARED_LEN],
            dynamics_and_jacobians: [Real; #module::DYNAMICS_AND_JACOBIANS_PREPARED_LEN],
        }

        impl #ty {
            /// Number of inputs.
            pub const INPUTS: usize = #nu;

            /// Validates the parameters once and does the parameter-only work of
            /// every function (the generated `prepare_*`); every evaluation after
            /// that is unchecked and does only the per-call work.
            ///
            /// # Errors
            ///
            /// The first parameter rule broken.
            pub fn new(params: #params) -> Result<Self, ParamError> {
                params.validate()?;
                let values = params.to_array();
                Ok(Self {
                    params,
                    values,
                    dynamics: #module::prepare_dynamics(&values),
                    jacobians: #module::prepare_jacobians(&values),
                    dynamics_and_jacobians: #module::prepare_dynamics_and_jacobians(&values),
                })
            }

            /// The validated parameters.
            #[must_use]
            pub const fn params(&self) -> &#params {
                &self.params
            }

            /// The parameter array passed to the generated functions.
            #[must_use]
            pub const fn param_array(&self) -> &[Real; #module::params::LEN] {
                &self.values
            }

            /// State derivative `x_dot = f(x, u)`, in state order.
            #[inline]
            #[must_use]
            pub fn dynamics(&self, x: &[Real; #nx], u: &[Real; #nu]) -> [Real; #nx] {
                #module::dynamics_prepared(x, u, &self.dynamics)
            }

            /// `(A, B)` with `A = df/dx` (NX x NX) and `B = df/du` (NX x NU), flat
            /// column-major: `A[row + NX*col]`.
            #[inline]
            #[must_use]
            pub fn jacobians(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
            ) -> ([Real; #module::JACOBIANS_A_LEN], [Real; #module::JACOBIANS_B_LEN]) {
                #module::jacobians_prepared(x, u, &self.jacobians)
            }

            /// `(f, A, B)` in one pass that shares intermediate terms.
            #[inline]
            #[must_use]
            pub fn dynamics_and_jacobians(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
            ) -> ([Real; #nx], [Real; #module::JACOBIANS_A_LEN], [Real; #module::JACOBIANS_B_LEN]) {
                #module::dynamics_and_jacobians_prepared(x, u, &self.dynamics_and_jacobians)
            }

            /// [`Self::jacobians`] into caller-owned arrays, writing only the
            /// structural non-zeros: zero `a` and `b` once (`[0.0; N]`), then
            /// call this as often as needed; the entries it never writes stay
            /// zero. Cheaper than [`Self::jacobians`], which writes every entry.
            #[inline]
            pub fn jacobians_into(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
                a: &mut [Real; #module::JACOBIANS_A_LEN],
                b: &mut [Real; #module::JACOBIANS_B_LEN],
            ) {
                #module::jacobians_prepared_into(x, u, &self.jacobians, a, b);
            }

            /// [`Self::dynamics_and_jacobians`] into caller-owned arrays, writing
            /// only the structural non-zeros of `a` and `b` (zero them once; see
            /// [`Self::jacobians_into`]) and every entry of `f`.
            #[inline]
            pub fn dynamics_and_jacobians_into(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
                f: &mut [Real; #nx],
                a: &mut [Real; #module::JACOBIANS_A_LEN],
                b: &mut [Real; #module::JACOBIANS_B_LEN],
            ) {
                #module::dynamics_and_jacobians_prepared_into(x, u, &self.dynamics_and_jacobians, f, a, b);
            }

            /// Checks `x` and `u`: finite values and the model's attitude and
            /// input rules.
            ///
            /// # Errors
            ///
            /// The first entry refused.
            pub fn check(x: &[Real; #nx], u: &[Real; #nu]) -> Result<(), InputError> {
                #check_state
                model::check_finite_input(u, &#module::#input::LABELS)?;
                #check_input
            }

            /// [`Self::dynamics`] after [`Self::check`].
            ///
            /// # Errors
            ///
            /// What [`Self::check`] refuses.
            pub fn checked_dynamics(&self, x: &[Real; #nx], u: &[Real; #nu]) -> Result<[Real; #nx], InputError> {
                Self::check(x, u)?;
                Ok(self.dynamics(x, u))
            }

            /// [`Self::jacobians`] after [`Self::check`].
            ///
            /// # Errors
            ///
            /// What [`Self::check`] refuses.
            pub fn checked_jacobians(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
            ) -> Result<([Real; #module::JACOBIANS_A_LEN], [Real; #module::JACOBIANS_B_LEN]), InputError> {
                Self::check(x, u)?;
                Ok(self.jacobians(x, u))
            }

            /// [`Self::dynamics_and_jacobians`] after [`Self::check`].
            ///
            /// # Errors
            ///
            /// What [`Self::check`] refuses.
            #[allow(clippy::type_complexity, reason = "the triple is the API: f, A, B")]
            pub fn checked_dynamics_and_jacobians(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
            ) -> Result<([Real; #nx], [Real; #module::JACOBIANS_A_LEN], [Real; #module::JACOBIANS_B_LEN]), InputError> {
                Self::check(x, u)?;
                Ok(self.dynamics_and_jacobians(x, u))
            }

            /// [`Self::dynamics`] on nalgebra vectors.
            #[must_use]
            pub fn dynamics_vector(&self, x: &SVector<Real, { #nx }>, u: &SVector<Real, { #nu }>) -> SVector<Real, { #nx }> {
                SVector::from(self.dynamics(&(*x).into(), &(*u).into()))
            }

            /// [`Self::jacobians`] as nalgebra matrices `(A, B)`.
            #[must_use]
            pub fn jacobian_matrices(
                &self,
                x: &SVector<Real, { #nx }>,
                u: &SVector<Real, { #nu }>,
            ) -> (SMatrix<Real, { #nx }, { #nx }>, SMatrix<Real, { #nx }, { #nu }>) {
                let (a, b) = self.jacobians(&(*x).into(), &(*u).into());
                // Both sides are column-major, so the flat arrays are the storage.
                (SMatrix::from_column_slice(&a), SMatrix::from_column_slice(&b))
            }

            /// [`Self::dynamics`] of every state: `out[k] = f(x[k], u[k])`, bit
            /// for bit what `self.dynamics(&x[k], &u[k])` returns, computed
            /// [`BATCH_LANES`] states at a time (vectorised across them).
            /// Unchecked, like [`Self::dynamics`].
            ///
            /// # Errors
            ///
            /// [`BatchLengthError`] when `x`, `u` and `out` differ in length;
            /// then `out` is left as it was.
            pub fn dynamics_batch(
                &self,
                x: &[[Real; #nx]],
                u: &[[Real; #nu]],
                out: &mut [[Real; #nx]],
            ) -> Result<(), BatchLengthError> {
                model::batch(x, u, out, |x, u, out| #module::dynamics_lanes(x, u, &self.dynamics, out), |x, u| self.dynamics(x, u))
            }

            /// [`Self::dynamics_batch`] in the entry-major layout: each chunk
            /// holds [`BATCH_LANES`] states entry by entry
            /// ([`Columns`](math::Columns)), `out[c]` the derivatives of
            /// chunk `c`'s states, bit for bit what [`Self::dynamics`] returns
            /// for each. The generated lane-wise code reads and writes such a
            /// chunk with contiguous loads and stores, where an array of states
            /// has each entry gathered from [`BATCH_LANES`] vectors: the layout
            /// for a sampling controller that keeps its rollouts in it.
            ///
            /// # Errors
            ///
            /// [`BatchLengthError`] (counting states) when `x`, `u` and `out`
            /// differ in length; then `out` is left as it was.
            pub fn dynamics_batch_columns(
                &self,
                x: &[math::Columns<{ #nx }, BATCH_LANES>],
                u: &[math::Columns<{ #nu }, BATCH_LANES>],
                out: &mut [math::Columns<{ #nx }, BATCH_LANES>],
            ) -> Result<(), BatchLengthError> {
                model::batch_columns(x, u, out, |x, u, out| #module::dynamics_lanes(x, u, &self.dynamics, out))
            }

            /// [`Self::step`] of every state with its input held, one `dt`:
            /// bit for bit what `self.step(&x[k], &u[k], dt)` returns, the
            /// four stages computed [`BATCH_LANES`] states at a time.
            /// Unchecked, like [`Self::step`].
            ///
            /// # Errors
            ///
            /// [`BatchLengthError`] when `x`, `u` and `out` differ in length;
            /// then `out` is left as it was.
            pub fn step_batch(
                &self,
                x: &[[Real; #nx]],
                u: &[[Real; #nu]],
                dt: Real,
                out: &mut [[Real; #nx]],
            ) -> Result<(), BatchLengthError> {
                model::step_batch(x, u, dt, out, |x, u, out| #module::dynamics_lanes(x, u, &self.dynamics, out), |x, u| self.step(x, u, dt))
            }

            /// One classical RK4 step of length `dt` (s) with the input `u`
            /// held: `x_next = x + dt/6 (k1 + 2 k2 + 2 k3 + k4)` over
            /// [`Self::dynamics`]. Unchecked; see [`Self::checked_step`].
            #[inline]
            #[must_use]
            pub fn step(&self, x: &[Real; #nx], u: &[Real; #nu], dt: Real) -> [Real; #nx] {
                discrete::rk4_step(|x| self.dynamics(x, u), x, dt)
            }

            /// `(x_next, F, G)` of one RK4 step: `F = d x_next / dx` and
            /// `G = d x_next / du`, flat column-major, exact to rounding (the
            /// chain rule through the four stages of
            /// [`Self::dynamics_and_jacobians_into`], over the structural
            /// non-zeros of `A`: [`discrete::rk4_step_and_jacobians_sparse`]).
            #[inline]
            #[must_use]
            pub fn step_and_jacobians(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
                dt: Real,
            ) -> ([Real; #nx], [Real; #module::JACOBIANS_A_LEN], [Real; #module::JACOBIANS_B_LEN]) {
                discrete::rk4_step_and_jacobians_sparse::<
                    Self,
                    { #nx },
                    #na,
                    #width,
                    { #module::JACOBIANS_A_LEN },
                    { #module::JACOBIANS_B_LEN },
                >(
                    |x, f, a, b| self.dynamics_and_jacobians_into(x, u, f, a, b),
                    x,
                    dt,
                )
            }

            /// Checks a step's arguments: `dt` finite and positive, then `x`
            /// and `u` as [`Self::check`] does.
            ///
            /// # Errors
            ///
            /// The first argument refused.
            pub fn check_step(x: &[Real; #nx], u: &[Real; #nu], dt: Real) -> Result<(), InputError> {
                step::check_step_length(dt)?;
                Self::check(x, u)
            }

            /// [`Self::step`] after [`Self::check_step`].
            ///
            /// # Errors
            ///
            /// What [`Self::check_step`] refuses.
            pub fn checked_step(&self, x: &[Real; #nx], u: &[Real; #nu], dt: Real) -> Result<[Real; #nx], InputError> {
                Self::check_step(x, u, dt)?;
                Ok(self.step(x, u, dt))
            }

            /// [`Self::step_and_jacobians`] after [`Self::check_step`].
            ///
            /// # Errors
            ///
            /// What [`Self::check_step`] refuses.
            #[allow(clippy::type_complexity, reason = "the triple is the API: x_next, F, G")]
            pub fn checked_step_and_jacobians(
                &self,
                x: &[Real; #nx],
                u: &[Real; #nu],
                dt: Real,
            ) -> Result<([Real; #nx], [Real; #module::JACOBIANS_A_LEN], [Real; #module::JACOBIANS_B_LEN]), InputError> {
                Self::check_step(x, u, dt)?;
                Ok(self.step_and_jacobians(x, u, dt))
            }

            /// [`Self::step_and_jacobians`] on nalgebra vectors: `(x_next, F, G)`.
            #[must_use]
            pub fn step_and_jacobian_matrices(
                &self,
                x: &SVector<Real, { #nx }>,
                u: &SVector<Real, { #nu }>,
                dt: Real,
            ) -> (SVector<Real, { #nx }>, SMatrix<Real, { #nx }, { #nx }>, SMatrix<Real, { #nx }, { #nu }>) {
                let (x_next, f, g) = self.step_and_jacobians(&(*x).into(), &(*u).into(), dt);
                (SVector::from(x_next), SMatrix::from_column_slice(&f), SMatrix::from_column_slice(&g))
            }
        }

        impl Model for #ty {
            const NAME: &'static str = #name;
            const TYPE: crate::kind::ModelType = #model_type;
            const ATTITUDE: crate::kind::Attitude = #attitude;
            const ATTITUDE_ENTRIES: &'static [usize] = &[#(#entries_lit),*];
            const STATE_LEN: usize = #nx;
            const INPUT_LEN: usize = #nu;
            const PARAMS_LEN: usize = #module::params::LEN;
            const STATE_LABELS: &'static [&'static str] = &#module::#state::LABELS;
            const STATE_UNITS: &'static [&'static str] = &#module::#state::UNITS;
            const INPUT_LABELS: &'static [&'static str] = &#module::#input::LABELS;
            const INPUT_UNITS: &'static [&'static str] = &#module::#input::UNITS;
            const REST: [Real; #nx] = #rest;
            #sparsity
            type Params = #params;
            type State = [Real; #nx];
            type Input = [Real; #nu];
            type StateJacobian = [Real; #module::JACOBIANS_A_LEN];
            type InputJacobian = [Real; #module::JACOBIANS_B_LEN];
            #[cfg(feature = "f32")]
            type Single = #single;

            fn new(params: #params) -> Result<Self, ParamError> {
                Self::new(params)
            }
            fn params(&self) -> &#params {
                Self::params(self)
            }
            fn into_any(self) -> AnyModel {
                AnyModel::#ty(self)
            }
            #conversions
            fn check(x: &Self::State, u: &Self::Input) -> Result<(), InputError> {
                Self::check(x, u)
            }
            #[inline]
            fn dynamics(&self, x: &Self::State, u: &Self::Input) -> Self::State {
                Self::dynamics(self, x, u)
            }
            #[inline]
            fn jacobians(&self, x: &Self::State, u: &Self::Input) -> (Self::StateJacobian, Self::InputJacobian) {
                Self::jacobians(self, x, u)
            }
            #[inline]
            fn dynamics_and_jacobians(&self, x: &Self::State, u: &Self::Input) -> (Self::State, Self::StateJacobian, Self::InputJacobian) {
                Self::dynamics_and_jacobians(self, x, u)
            }
            #[inline]
            fn jacobians_into(&self, x: &Self::State, u: &Self::Input, a: &mut Self::StateJacobian, b: &mut Self::InputJacobian) {
                Self::jacobians_into(self, x, u, a, b);
            }
            #[inline]
            fn dynamics_and_jacobians_into(
                &self,
                x: &Self::State,
                u: &Self::Input,
                f: &mut Self::State,
                a: &mut Self::StateJacobian,
                b: &mut Self::InputJacobian,
            ) {
                Self::dynamics_and_jacobians_into(self, x, u, f, a, b);
            }
            fn dynamics_batch(&self, x: &[Self::State], u: &[Self::Input], out: &mut [Self::State]) -> Result<(), BatchLengthError> {
                Self::dynamics_batch(self, x, u, out)
            }
            fn step_batch(&self, x: &[Self::State], u: &[Self::Input], dt: Real, out: &mut [Self::State]) -> Result<(), BatchLengthError> {
                Self::step_batch(self, x, u, dt, out)
            }
            #[inline]
            fn step(&self, x: &Self::State, u: &Self::Input, dt: Real) -> Self::State {
                Self::step(self, x, u, dt)
            }
            #[inline]
            fn step_and_jacobians(&self, x: &Self::State, u: &Self::Input, dt: Real) -> (Self::State, Self::StateJacobian, Self::InputJacobian) {
                Self::step_and_jacobians(self, x, u, dt)
            }
        }
    };
    out.extend(tangents);
    if entry.is_multirotor() {
        out.extend(rotorcraft(entry, entries));
    }
    if std::ptr::eq(entry.owner, entry.ir) {
        out.extend(parameter_set(entry));
    }
    out
}

/// The `Model` constants `A_COLIND`, `A_ROW`, `B_COLIND`, `B_ROW`: the
/// compressed-column patterns of the outputs `A` and `B` of the IR's
/// `jacobians`, from its structural non-zeros (sorted by column, then row).
fn jacobian_sparsity(entry: &Entry<'_>) -> TokenStream {
    let jacobians = entry
        .ir
        .function("jacobians")
        .expect("a model type's IR has `jacobians`");
    let mut out = TokenStream::new();
    for (name, output) in ["A", "B"].into_iter().zip(jacobians.outputs()) {
        assert_eq!(
            output.name(),
            name,
            "{}: the outputs of `jacobians` are (A, B)",
            entry.ir.file()
        );
        let index = |n: usize| {
            Literal::u16_unsuffixed(
                u16::try_from(n).expect("a Jacobian has fewer than 2^16 entries"),
            )
        };
        let mut colind = vec![0; output.cols() + 1];
        for nonzero in output.nonzeros() {
            colind[nonzero.col + 1] += 1;
        }
        for c in 0..output.cols() {
            colind[c + 1] += colind[c];
        }
        let colind = colind.into_iter().map(index);
        let rows = output.nonzeros().iter().map(|nonzero| index(nonzero.row));
        let colind_name = format_ident!("{name}_COLIND");
        let row_name = format_ident!("{name}_ROW");
        out.extend(quote! {
            const #colind_name: &'static [u16] = &[#(#colind),*];
            const #row_name: &'static [u16] = &[#(#rows),*];
        });
    }
    out
}

/// The `discrete::TangentRows` impl of a model type, which its
/// `step_and_jacobians` (`discrete::rk4_step_and_jacobians_sparse`) calls:
/// `ACTIVE`, the state columns where `A` has a structural non-zero (the
/// first slots of a tangent row; the inputs follow, padded to whole 16-byte
/// vectors of the scalar), and the stage rows as straight-line code over
/// the IR's patterns of `jacobians`: `first` (`[A | B]` over the slots) and
/// `next` (row `r` is `[A | B]`'s row plus the sum over `A[r, k] != 0` of
/// `c A[r, k] t[k]`). With it, the number of active columns and the row
/// width.
fn step_tangents(entry: &Entry<'_>, scalar: Scalar) -> (TokenStream, Literal, Literal) {
    let ty = &entry.ty;
    let module = &entry.module;
    let jacobians = entry
        .ir
        .function("jacobians")
        .expect("a model type's IR has `jacobians`");
    let (a, b) = (&jacobians.outputs()[0], &jacobians.outputs()[1]);
    let (n, nu) = (a.rows(), b.cols());
    let mut active: Vec<usize> = a.nonzeros().iter().map(|nonzero| nonzero.col).collect();
    active.sort_unstable();
    active.dedup();
    let slot = |col: usize| {
        active
            .iter()
            .position(|&c| c == col)
            .expect("an active column")
    };
    let lanes = match scalar {
        Scalar::F64 => 2,
        Scalar::F32 => 4,
    };
    let width = usize_lit((active.len() + nu).div_ceil(lanes) * lanes);
    let (na, nx) = (usize_lit(active.len()), usize_lit(n));
    let mut first = Vec::new();
    let mut rows = Vec::new();
    for r in 0..n {
        let row = usize_lit(r);
        let mut terms = Vec::new();
        for nonzero in a.nonzeros().iter().filter(|nonzero| nonzero.row == r) {
            let (index, k) = (usize_lit(r + n * nonzero.col), usize_lit(nonzero.col));
            let s = usize_lit(slot(nonzero.col));
            first.push(quote!(t[#row][#s] = a[#index];));
            terms.push(quote! {
                row[#s] += a[#index];
                discrete::multiply_add(&mut row, c * a[#index], &t[#k]);
            });
        }
        for nonzero in b.nonzeros().iter().filter(|nonzero| nonzero.row == r) {
            let index = usize_lit(r + n * nonzero.col);
            let s = usize_lit(active.len() + nonzero.col);
            first.push(quote!(t[#row][#s] = b[#index];));
            terms.push(quote!(row[#s] += b[#index];));
        }
        rows.push(quote! {
            {
                let mut row = [0.0; #width];
                #(#terms)*
                discrete::multiply_add(&mut sum[#row], weight, &row);
                out[#row] = row;
            }
        });
    }
    let active_lit = active.iter().map(|&c| usize_lit(c));
    let tokens = quote! {
        impl discrete::TangentRows<
            #nx,
            #na,
            #width,
            { #module::JACOBIANS_A_LEN },
            { #module::JACOBIANS_B_LEN },
        > for #ty {
            const ACTIVE: [usize; #na] = [#(#active_lit),*];

            #[inline]
            fn first(
                a: &[Real; #module::JACOBIANS_A_LEN],
                b: &[Real; #module::JACOBIANS_B_LEN],
                t: &mut [[Real; #width]; #nx],
            ) {
                #(#first)*
            }

            // One copy, called once per stage: three inlined copies of the
            // rows measure slower (the instruction cache).
            #[inline(never)]
            fn next(
                a: &[Real; #module::JACOBIANS_A_LEN],
                b: &[Real; #module::JACOBIANS_B_LEN],
                c: Real,
                t: &[[Real; #width]; #nx],
                out: &mut [[Real; #width]; #nx],
                weight: Real,
                sum: &mut [[Real; #width]; #nx],
            ) {
                #(#rows)*
            }
        }
    };
    (tokens, na, width)
}

/// `from_euler_state` and `to_euler_state` of `entry`: the identity for an
/// Euler-angle model; for a quaternion model the generated conversions on
/// the attitude entries, the other entries paired in order with those of
/// its Euler-angle twin's state.
fn attitude_conversions(entry: &Entry<'_>, entries: &[Entry<'_>]) -> TokenStream {
    let module = &entry.module;
    if entry.representation() == Representation::Euler {
        return quote! {
            fn from_euler_state(x: &[Real; crate::state::LEN]) -> Self::State {
                *x
            }
            fn to_euler_state(x: &Self::State) -> [Real; crate::state::LEN] {
                *x
            }
        };
    }
    let twin = entries
        .iter()
        .find(|e| Some(e.ir.model()) == entry.ir.kind().twin.as_deref())
        .expect("a quaternion model's twin is checked to exist");
    let (q, e) = (entry.entries(), twin.entries());
    let others = |attitude: &[usize], len: usize| -> Vec<usize> {
        (0..len).filter(|i| !attitude.contains(i)).collect()
    };
    let (mine, theirs) = (others(q, entry.state.len()), others(e, twin.state.len()));
    let pairs: Vec<(Literal, Literal)> = mine
        .iter()
        .zip(&theirs)
        .map(|(&m, &t)| (usize_lit(m), usize_lit(t)))
        .collect();
    let (m_idx, t_idx): (Vec<_>, Vec<_>) = pairs.into_iter().unzip();
    let q_lit: Vec<Literal> = q.iter().map(|&i| usize_lit(i)).collect();
    let e_lit: Vec<Literal> = e.iter().map(|&i| usize_lit(i)).collect();
    let (q_pos, e_pos): (Vec<Literal>, Vec<Literal>) = (
        (0..4).map(usize_lit).collect(),
        (0..3).map(usize_lit).collect(),
    );
    quote! {
        fn from_euler_state(x: &[Real; crate::state::LEN]) -> Self::State {
            let q = #module::euler_to_quaternion(&[#(x[#e_lit]),*]);
            let mut out = [0.0; #module::state::LEN];
            #(out[#q_lit] = q[#q_pos];)*
            #(out[#m_idx] = x[#t_idx];)*
            out
        }
        fn to_euler_state(x: &Self::State) -> [Real; crate::state::LEN] {
            let e = #module::quaternion_to_euler(&[#(x[#q_lit]),*]);
            let mut out = [0.0; crate::state::LEN];
            #(out[#e_lit] = e[#e_pos];)*
            #(out[#t_idx] = x[#m_idx];)*
            out
        }
    }
}

fn rotorcraft(entry: &Entry<'_>, entries: &[Entry<'_>]) -> TokenStream {
    let Entry { ty, module, .. } = entry;
    let kind = entry.ir.kind();
    let airframe = kind.airframe.as_deref().unwrap_or_default();
    let twin = entries
        .iter()
        .find(|e| Some(e.ir.model()) == kind.twin.as_deref())
        .map(|e| e.ty.clone())
        .expect("a multirotor's twin is checked to exist");
    let (euler, quaternion) = match entry.representation() {
        Representation::Euler => (quote!(Self), quote!(#twin)),
        Representation::Quaternion => (quote!(#twin), quote!(Self)),
    };
    let labels = entry.params.labels();
    let rows = kind.rotors.iter().map(|rotor| {
        let coordinates = rotor.position.iter().map(|c| {
            let index = usize_lit(
                labels
                    .iter()
                    .position(|l| *l == c.parameter)
                    .expect("validated"),
            );
            let name = &c.parameter;
            let scale = f64_lit(c.scale);
            quote!(crate::kind::Coordinate { parameter: #index, name: #name, scale: #scale })
        });
        let axis = rotor.axis.iter().map(|&a| f64_lit(a));
        let turning = Literal::i8_unsuffixed(rotor.turning);
        let motor = Literal::u32_unsuffixed(rotor.px4_motor);
        quote!(crate::kind::RotorGeometry {
            position: [#(#coordinates),*],
            axis: [#(#axis),*],
            turning: #turning,
            px4_motor: #motor,
        })
    });
    // A table whose every coordinate is one length parameter times a number
    // is a layout in units of that parameter (the seed quadrotor's `l/2`);
    // otherwise each coordinate is a parameter of its own.
    let first = kind
        .rotors
        .first()
        .map(|r| r.position[0].parameter.as_str());
    let shared = kind.rotors.iter().all(|r| {
        r.position
            .iter()
            .all(|c| Some(c.parameter.as_str()) == first)
    });
    let positions = if shared {
        let corners = kind.rotors.iter().map(|r| {
            let x = f64_lit(2.0 * r.position[0].scale);
            let y = f64_lit(2.0 * r.position[1].scale);
            quote!([#x, #y])
        });
        quote!(multirotor::RotorPositions::Square { corners: &[#(#corners),*] })
    } else {
        quote!(multirotor::RotorPositions::PerRotor)
    };
    quote! {
        impl Rotorcraft for #ty {
            type Euler = #euler;
            type Quaternion = #quaternion;
            type Allocation = [Real; #module::ALLOCATION_MATRIX_G_LEN];
            const AIRFRAME: &'static str = #airframe;
            const POSITIONS: multirotor::RotorPositions = #positions;
            const ROTORS: &'static [crate::kind::RotorGeometry] = &[#(#rows),*];
            fn allocation_matrix(&self) -> Self::Allocation {
                #module::allocation_matrix(&self.values)
            }
        }
    }
}

/// The `ParameterSet` impl of the parameter struct `entry` owns, and for a
/// multirotor its `validate` (the rules of every rotor table).
fn parameter_set(entry: &Entry<'_>) -> TokenStream {
    let Entry { ty, .. } = entry;
    let params = entry.params_ty();
    let name = entry.ir.model();
    let validate = if entry.is_multirotor() {
        quote! {
            impl #params {
                /// Checks that the parameters are physical: each on its own as
                /// the derivation declares it ([`Self::check_entries`]), then
                /// the rules of every rotor table (`params::check_multirotor`):
                /// `J` positive definite, no two rotor discs of one plane
                /// overlapping, a hover rotor speed that is a positive finite
                /// number.
                ///
                /// # Errors
                ///
                /// The first rule broken, naming the parameters.
                pub fn validate(&self) -> Result<(), ParamError> {
                    self.check_entries()?;
                    params::check_multirotor(self, &self.to_array(), <#ty as Rotorcraft>::ROTORS)
                }
            }
        }
    } else {
        TokenStream::new()
    };
    quote! {
        pub use #params;

        #validate

        impl ParameterSet for #params {
            const MODEL: &'static str = #name;
            const NAMES: &'static [&'static str] = &<#params>::NAMES;
            const UNITS: &'static [&'static str] = &<#params>::UNITS;
            const CONSTRAINTS: &'static [crate::Constraint] = &<#params>::CONSTRAINTS;
            const SAMPLES: &'static [crate::Sample] = &<#params>::SAMPLES;

            fn get(&self, name: &str) -> Option<Real> {
                <#params>::get(self, name)
            }
            fn set(&mut self, name: &str, value: Real) -> Result<(), ParamError> {
                <#params>::set(self, name, value)
            }
            fn validate(&self) -> Result<(), ParamError> {
                <#params>::validate(self)
            }
        }
    }
}

/// `MODELS`, `AnyModel` and `visit_model_type`.
fn registry(entries: &[Entry<'_>], scalar: Scalar) -> TokenStream {
    let names: Vec<&str> = entries.iter().map(|e| e.ir.model()).collect();
    let count = usize_lit(names.len());
    let types: Vec<&proc_macro2::Ident> = entries.iter().map(|e| &e.ty).collect();
    let visit_value = entries.iter().map(|e| {
        let ty = &e.ty;
        if e.is_multirotor() {
            quote!(AnyModel::#ty(model) => visitor.visit_multirotor(model))
        } else {
            quote!(AnyModel::#ty(model) => visitor.visit(model))
        }
    });
    let visit_type = entries.iter().map(|e| {
        let ty = &e.ty;
        let name = e.ir.model();
        if e.is_multirotor() {
            quote!(#name => visitor.visit_multirotor::<_, _, #ty>())
        } else {
            quote!(#name => visitor.visit::<#ty>())
        }
    });
    let build = match scalar {
        Scalar::F64 => quote!(crate::by_name::build),
        Scalar::F32 => quote!(crate::f32::build_single),
    };
    let build_arms = entries.iter().map(|e| {
        let ty = &e.ty;
        let name = e.ir.model();
        let wide = match scalar {
            Scalar::F64 => quote!(#ty),
            Scalar::F32 => quote!(crate::#ty),
        };
        quote!(#name => #build::<#wide>(params).map(AnyModel::#ty))
    });
    let name_arms = entries.iter().map(|e| {
        let ty = &e.ty;
        let name = e.ir.model();
        quote!(AnyModel::#ty(_) => #name)
    });
    quote! {
        /// The names of the models compiled in, in IR-file order: the names
        /// [`AnyModel::new`] and [`visit_model_type`] know.
        pub const MODELS: [&str; #count] = [#(#names),*];

        /// Any model compiled in, chosen by name at run time (for the CLI and
        /// the bindings): one variant per model type.
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(clippy::large_enum_variant, reason = "a model is built once and evaluated many times; no box on a no_std target")]
        pub enum AnyModel {
            #(
                #[allow(missing_docs)]
                #types(#types),
            )*
        }

        impl AnyModel {
            /// The model called `name` with its default parameters, each of
            /// `params` (name, value) set over them, validated.
            ///
            /// # Errors
            ///
            /// [`crate::ModelError`]: an unknown model or parameter name, or the
            /// first parameter rule broken.
            pub fn new<'a>(name: &'a str, params: &[(&'a str, f64)]) -> Result<Self, crate::ModelError<'a>> {
                match name {
                    #(#build_arms,)*
                    _ => Err(crate::ModelError::UnknownModel { name, known: &MODELS }),
                }
            }

            /// The model's name.
            #[must_use]
            pub const fn name(&self) -> &'static str {
                match self {
                    #(#name_arms,)*
                }
            }

            /// Calls the visitor with the model (its type bound).
            pub fn visit<V: ModelVisitor>(&self, visitor: V) -> V::Output {
                match self {
                    #(#visit_value,)*
                }
            }
        }

        /// Calls the visitor with the type of the model called `name`; `None`
        /// for a name that is not one of [`MODELS`].
        pub fn visit_model_type<V: TypeVisitor>(name: &str, visitor: V) -> Option<V::Output> {
            Some(match name {
                #(#visit_type,)*
                _ => return None,
            })
        }
    }
}
