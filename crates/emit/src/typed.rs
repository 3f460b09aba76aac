//! The typed layer: what follows from the IR's metadata, generated so that
//! no hand-written code restates it.
//!
//! Per vector, a module with its length, one index constant per entry, its
//! labels, units and entry docs, and the constant tables attached to it.
//! Per parameter vector, a struct with one named field per entry, `Default`
//! (the derivation's defaults), conversion to and from the array the
//! functions take, and access by name. Per function output, its shape.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::error::EmitError;
use crate::ir::{Constant, Constraint, Function, Ir, Sample, Vector, VectorKind};
use crate::rust::doc_attrs;
use crate::scalar::Scalar;

/// The hand-written types the generated parameter API names, as paths the
/// generated code sees (`crate::ParamError`, ...).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParameterTypes {
    /// The error type of `set` and `check_entries` (`crate::ParamError`).
    pub error_type: String,
    /// The value `set` returns for an unknown name (`crate::ParamError::UnknownName`).
    pub unknown_name: String,
    /// The constraint type (`crate::Constraint`): an enum with the variants
    /// `Positive`, `NonNegative`, `Free` and `Range { min: f64, max: f64 }`,
    /// and a method `check(self, name: &'static str, value: f64) ->
    /// Result<(), error_type>` that refuses a value that is not finite or
    /// breaks the constraint.
    pub constraint_type: String,
    /// The sampling-range type (`crate::Sample`): an enum with the variants
    /// `Uniform { min: f64, max: f64 }` and `LogUniform { min: f64, max: f64 }`.
    pub sample_type: String,
}

/// [`ParameterTypes`] parsed into the generated code's syntax.
struct ParsedTypes {
    error_type: syn::Type,
    unknown_name: syn::Expr,
    constraint_type: syn::Path,
    sample_type: syn::Path,
}

impl ParsedTypes {
    fn parse(file: &str, types: &ParameterTypes) -> Result<Self, EmitError> {
        fn parse<T: syn::parse::Parse>(file: &str, what: &str, text: &str) -> Result<T, EmitError> {
            syn::parse_str(text).map_err(|e| {
                EmitError::new(
                    crate::Location::file(file),
                    crate::ErrorKind::Options,
                    format!("parameter {what} `{text}` does not parse: {e}"),
                )
            })
        }
        Ok(ParsedTypes {
            error_type: parse(file, "error type", &types.error_type)?,
            unknown_name: parse(file, "unknown-name value", &types.unknown_name)?,
            constraint_type: parse(file, "constraint type", &types.constraint_type)?,
            sample_type: parse(file, "sample type", &types.sample_type)?,
        })
    }
}

/// `rigid_body` -> `RigidBody`: the type name of a model or vector name.
#[must_use]
pub fn camel_case(name: &str) -> String {
    name.split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars.next().map_or_else(String::new, |first| {
                first.to_ascii_uppercase().to_string() + chars.as_str()
            })
        })
        .collect()
}

/// The name of the struct generated for parameter vector `vector` of `ir`:
/// the model's and the vector's names in camel case (`QuadrotorParams`).
#[must_use]
pub fn parameter_struct_name(ir: &Ir, vector: &Vector) -> String {
    camel_case(ir.model()) + &camel_case(vector.name())
}

/// Float literals of the typed layer, for the literal round-trip test.
pub(crate) struct Literals<'a> {
    pub(crate) file: &'a str,
    pub(crate) bits: &'a mut Vec<u64>,
    /// The type the values are written in.
    pub(crate) scalar: Scalar,
}

impl Literals<'_> {
    fn float(&mut self, value: f64) -> Result<TokenStream, EmitError> {
        let bits = value.to_bits();
        // Every use, in order: the caller keeps the first of each (a search
        // here was quadratic in the number of distinct literals).
        self.bits.push(bits);
        lex(self.file, &self.scalar.literal(bits))
    }

    /// `value` as an `f64` literal whatever the scalar: the constraints and
    /// sampling ranges are the hand-written `f64` types' in either precision.
    fn wide(&mut self, value: f64) -> Result<TokenStream, EmitError> {
        let bits = value.to_bits();
        if self.scalar == Scalar::F64 {
            self.bits.push(bits);
        }
        lex(self.file, &Scalar::F64.literal(bits))
    }

    /// The type the values are written in, as tokens.
    fn real(&self) -> TokenStream {
        self.scalar.ty()
    }
}

fn lex(file: &str, text: &str) -> Result<TokenStream, EmitError> {
    text.parse::<TokenStream>()
        .map_err(|e| EmitError::format(file, format!("cannot lex `{text}`: {e}"), text.to_owned()))
}

/// Every item of the typed layer of `ir`.
pub(crate) fn typed_layer(
    ir: &Ir,
    types: Option<&ParameterTypes>,
    literals: &mut Literals<'_>,
) -> Result<TokenStream, EmitError> {
    let types = types
        .map(|t| ParsedTypes::parse(ir.file(), t))
        .transpose()?;
    let mut tokens = TokenStream::new();
    for vector in ir.vectors() {
        let tables: Vec<&Constant> = ir
            .constants()
            .iter()
            .filter(|c| c.vector() == vector.name())
            .collect();
        tokens.extend(vector_module(vector, &tables, types.as_ref(), literals)?);
    }
    for vector in ir.vectors() {
        if vector.kind() == VectorKind::Parameter {
            tokens.extend(parameter_struct(ir, vector, types.as_ref(), literals)?);
        }
    }
    for function in ir.functions() {
        tokens.extend(shape_constants(function));
    }
    Ok(tokens)
}

fn vector_module(
    vector: &Vector,
    tables: &[&Constant],
    types: Option<&ParsedTypes>,
    literals: &mut Literals<'_>,
) -> Result<TokenStream, EmitError> {
    let module = format_ident!("{}", vector.name());
    let len = Literal::usize_unsuffixed(vector.len());
    let kind = match vector.kind() {
        VectorKind::PerCall => "passed on every call",
        VectorKind::Parameter => "fixed for a model value (parameters)",
    };
    let module_doc = doc_attrs(&[
        format!("Vector `{}`: {}.", vector.name(), vector.doc()),
        String::new(),
        format!(
            "{} entr{}, {kind}; `LABELS[i]` names entry `i`.",
            vector.len(),
            if vector.len() == 1 { "y" } else { "ies" }
        ),
    ]);
    let indices = vector
        .labels()
        .iter()
        .zip(vector.entry_docs())
        .enumerate()
        .map(|(index, (label, doc))| {
            let constant = format_ident!("{}", label.to_ascii_uppercase());
            let index = Literal::usize_unsuffixed(index);
            let doc = doc_attrs(&[format!("`{label}`: {doc}")]);
            quote!(#doc pub const #constant: usize = #index;)
        });
    let labels = vector.labels().iter().map(String::as_str);
    let units = vector.units().iter().map(String::as_str);
    let docs = vector.entry_docs().iter().map(String::as_str);
    let mut table_items = Vec::with_capacity(tables.len());
    for table in tables {
        table_items.push(constant_table(table, literals)?);
    }
    let defaults = match vector.defaults() {
        Some(values) => {
            let values = values
                .iter()
                .map(|&v| literals.float(v))
                .collect::<Result<Vec<_>, _>>()?;
            let real = literals.real();
            quote! {
                /// The derivation's default of each entry, in order.
                pub const DEFAULTS: [#real; LEN] = [#(#values),*];
            }
        }
        None => quote!(),
    };
    let entry_rules = match types {
        Some(types) => entry_rules(vector, types, literals)?,
        None => quote!(),
    };
    Ok(quote! {
        #module_doc
        pub mod #module {
            /// Number of entries.
            pub const LEN: usize = #len;
            #(#indices)*
            /// Labels of the entries, in order (as in the IR and docs/model.md).
            pub const LABELS: [&str; LEN] = [#(#labels),*];
            /// SI unit of each entry, in order (`-` for dimensionless).
            pub const UNITS: [&str; LEN] = [#(#units),*];
            /// One line describing each entry, in order.
            pub const DOCS: [&str; LEN] = [#(#docs),*];
            #defaults
            #entry_rules
            #(#table_items)*
        }
    })
}

/// `CONSTRAINTS` and `SAMPLES` of a vector's module, in the hand-written types.
fn entry_rules(
    vector: &Vector,
    types: &ParsedTypes,
    literals: &mut Literals<'_>,
) -> Result<TokenStream, EmitError> {
    let constraint_type = &types.constraint_type;
    let sample_type = &types.sample_type;
    let mut constraints = Vec::with_capacity(vector.len());
    for constraint in vector.constraints() {
        constraints.push(match *constraint {
            Constraint::Positive => quote!(#constraint_type::Positive),
            Constraint::NonNegative => quote!(#constraint_type::NonNegative),
            Constraint::Free => quote!(#constraint_type::Free),
            Constraint::Range([min, max]) => {
                let (min, max) = (literals.wide(min)?, literals.wide(max)?);
                quote!(#constraint_type::Range { min: #min, max: #max })
            }
        });
    }
    let mut samples = Vec::with_capacity(vector.len());
    for sample in vector.samples() {
        let [min, max] = sample.bounds();
        let (min, max) = (literals.wide(min)?, literals.wide(max)?);
        samples.push(match sample {
            Sample::Uniform(_) => quote!(#sample_type::Uniform { min: #min, max: #max }),
            Sample::LogUniform(_) => quote!(#sample_type::LogUniform { min: #min, max: #max }),
        });
    }
    Ok(quote! {
        /// What the value of each entry must obey, in order.
        pub const CONSTRAINTS: [#constraint_type; LEN] = [#(#constraints),*];
        /// The range tests and sweeps draw each entry from, in order; every
        /// point of it obeys the entry's constraint.
        pub const SAMPLES: [#sample_type; LEN] = [#(#samples),*];
    })
}

fn constant_table(table: &Constant, literals: &mut Literals<'_>) -> Result<TokenStream, EmitError> {
    let name = format_ident!("{}", table.name().to_ascii_uppercase());
    let columns = table.col_labels();
    let columns_doc = columns
        .iter()
        .map(|label| format!("`{label}`"))
        .collect::<Vec<_>>()
        .join(", ");
    let mut rows = Vec::with_capacity(table.values().len());
    for row in table.values() {
        let values = row
            .iter()
            .map(|&v| literals.float(v))
            .collect::<Result<Vec<_>, _>>()?;
        rows.push(values);
    }
    let real = literals.real();
    if let [_single] = columns {
        let doc = doc_attrs(&[table.doc().to_owned()]);
        let values = rows.into_iter().flatten();
        Ok(quote!(#doc pub const #name: [#real; LEN] = [#(#values),*];))
    } else {
        let doc = doc_attrs(&[
            table.doc().to_owned(),
            String::new(),
            format!("One row per entry; columns {columns_doc}."),
        ]);
        let cols = Literal::usize_unsuffixed(columns.len());
        let rows = rows.into_iter().map(|row| quote!([#(#row),*]));
        Ok(quote!(#doc pub const #name: [[#real; #cols]; LEN] = [#(#rows),*];))
    }
}

fn parameter_struct(
    ir: &Ir,
    vector: &Vector,
    types: Option<&ParsedTypes>,
    literals: &mut Literals<'_>,
) -> Result<TokenStream, EmitError> {
    let name = format_ident!("{}", parameter_struct_name(ir, vector));
    let module = format_ident!("{}", vector.name());
    let fields: Vec<_> = vector
        .labels()
        .iter()
        .map(|label| format_ident!("{}", label.to_ascii_lowercase()))
        .collect();
    let field_docs = vector
        .entry_docs()
        .iter()
        .zip(vector.labels())
        .map(|(doc, label)| doc_attrs(&[format!("`{label}`: {doc}")]));
    let defaults = vector
        .defaults()
        .unwrap_or_default()
        .iter()
        .map(|&v| literals.float(v))
        .collect::<Result<Vec<_>, _>>()?;
    let labels: Vec<&str> = vector.labels().iter().map(String::as_str).collect();
    let list = labels.join(", ");
    let struct_doc = doc_attrs(&[
        format!(
            "Parameters of model `{}` (vector `{}`), in array order `[{list}]`.",
            ir.model(),
            vector.name()
        ),
        String::new(),
        vector.doc().to_owned(),
        String::new(),
        "`Default` is the derivation's default of each parameter.".to_owned(),
    ]);
    let real = literals.real();
    // The hand-written constraint checks `f64`: an `f32` widens exactly.
    let wide_value = match literals.scalar {
        Scalar::F64 => quote!(value),
        Scalar::F32 => quote!(f64::from(value)),
    };
    let checked = match types {
        Some(ParsedTypes {
            error_type,
            unknown_name,
            constraint_type,
            sample_type,
        }) => quote! {
            /// What the value of each parameter must obey, in array order.
            pub const CONSTRAINTS: [#constraint_type; #module::LEN] = #module::CONSTRAINTS;
            /// The range tests and sweeps draw each parameter from, in array
            /// order; every point of it obeys the constraint.
            pub const SAMPLES: [#sample_type; #module::LEN] = #module::SAMPLES;

            /// Sets the parameter called `name`; an error if there is none. The
            /// value is not checked here.
            ///
            /// # Errors
            ///
            #[doc = concat!(" `", stringify!(#unknown_name), "` for a name not in `NAMES`.")]
            pub fn set(&mut self, name: &str, value: #real) -> Result<(), #error_type> {
                let slot = self.get_mut(name).ok_or(#unknown_name)?;
                *slot = value;
                Ok(())
            }

            /// Checks each parameter on its own, in array order, against its
            /// declared constraint (`CONSTRAINTS`): finite, and positive,
            /// non-negative or in its range. Rules that relate several
            /// parameters are the hand-written `validate`'s.
            ///
            /// # Errors
            ///
            /// The first parameter that is not finite or breaks its constraint.
            pub fn check_entries(&self) -> Result<(), #error_type> {
                for ((name, value), constraint) in Self::NAMES
                    .into_iter()
                    .zip(self.to_array())
                    .zip(Self::CONSTRAINTS)
                {
                    constraint.check(name, #wide_value)?;
                }
                Ok(())
            }
        },
        None => quote!(),
    };
    let indices = labels
        .iter()
        .map(|label| format_ident!("{}", label.to_ascii_uppercase()));
    let conversions = match literals.scalar {
        Scalar::F64 => quote!(),
        Scalar::F32 => quote! {
            /// The parameters from their `f64` values in array order (the
            /// `f64` struct's `to_array()`), each rounded once to nearest.
            #[inline]
            #[must_use]
            pub const fn from_f64(values: &[f64; #module::LEN]) -> Self {
                let [#(#fields),*] = *values;
                Self { #(#fields: #fields as f32),* }
            }

            /// The parameters in array order, widened (exactly) to `f64`.
            #[inline]
            #[must_use]
            pub fn to_f64(&self) -> [f64; #module::LEN] {
                [#(f64::from(self.#fields)),*]
            }
        },
    };
    Ok(quote! {
        #struct_doc
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct #name {
            #(#field_docs pub #fields: #real,)*
        }

        impl Default for #name {
            fn default() -> Self {
                Self { #(#fields: #defaults,)* }
            }
        }

        impl #name {
            /// Length of the parameter array the generated functions take.
            pub const LEN: usize = #module::LEN;
            /// Parameter names, in array order.
            pub const NAMES: [&'static str; #module::LEN] = #module::LABELS;
            /// SI unit of each parameter, in array order (`-` for dimensionless).
            pub const UNITS: [&'static str; #module::LEN] = #module::UNITS;

            /// The parameter array, in order, as the generated functions take it.
            #[inline]
            #[must_use]
            pub const fn to_array(&self) -> [#real; #module::LEN] {
                [#(self.#fields),*]
            }

            /// Named parameters from an array in order (not checked).
            #[inline]
            #[must_use]
            pub const fn from_array(values: &[#real; #module::LEN]) -> Self {
                let [#(#fields),*] = *values;
                Self { #(#fields),* }
            }

            /// Position of the parameter called `name` in the array.
            #[must_use]
            pub fn index_of(name: &str) -> Option<usize> {
                Self::NAMES.iter().position(|candidate| *candidate == name)
            }

            /// Value of the parameter called `name`, if there is one.
            #[must_use]
            pub fn get(&self, name: &str) -> Option<#real> {
                Self::index_of(name).map(|index| self.to_array()[index])
            }

            /// The field of the parameter called `name`, if there is one.
            pub fn get_mut(&mut self, name: &str) -> Option<&mut #real> {
                match Self::index_of(name)? {
                    #(#module::#indices => Some(&mut self.#fields),)*
                    _ => None,
                }
            }

            #checked

            #conversions

            /// The first parameter, in array order, that is NaN or infinite, with its value.
            #[must_use]
            pub fn first_non_finite(&self) -> Option<(&'static str, #real)> {
                Self::NAMES
                    .iter()
                    .zip(self.to_array())
                    .find(|(_, value)| !value.is_finite())
                    .map(|(name, value)| (*name, value))
            }
        }
    })
}

/// `ROWS`, `COLS`, `LEN` and `NONZEROS` of each output of `function`, and its
/// operation count, as constants named `FUNCTION_OUTPUT_*`.
fn shape_constants(function: &Function) -> TokenStream {
    let prefix = function.name().to_ascii_uppercase();
    let mut tokens = TokenStream::new();
    let ops = format_ident!("{prefix}_OPS");
    let total = Literal::usize_unsuffixed(function.op_counts().total);
    let ops_doc = doc_attrs(&[format!(
        "Operations of [`{}()`] as derived (`input` and `const` excluded).",
        function.name()
    )]);
    tokens.extend(quote!(#ops_doc pub const #ops: usize = #total;));
    for output in function.outputs() {
        let base = format!("{prefix}_{}", output.name().to_ascii_uppercase());
        let link = format!("output `{}` of [`{}()`]", output.name(), function.name());
        for (suffix, value, what) in [
            ("ROWS", output.rows(), "Rows"),
            ("COLS", output.cols(), "Columns"),
            ("LEN", output.len(), "Entries (`ROWS * COLS`, column-major)"),
            ("NONZEROS", output.nonzeros().len(), "Structural non-zeros"),
        ] {
            let name = format_ident!("{base}_{suffix}");
            let value = Literal::usize_unsuffixed(value);
            let doc = doc_attrs(&[format!("{what} of {link}.")]);
            tokens.extend(quote!(#doc pub const #name: usize = #value;));
        }
    }
    tokens
}

#[cfg(test)]
mod tests {
    use super::camel_case;

    #[test]
    fn camel_case_joins_snake_parts() {
        assert_eq!(camel_case("rigid_body"), "RigidBody");
        assert_eq!(camel_case("params"), "Params");
        assert_eq!(camel_case("quadrotor_quat"), "QuadrotorQuat");
        assert_eq!(camel_case("_x__y"), "XY");
    }
}
