//! `dronegen-emit`: reads the dronegen IR (format version 3, described in
//! `generated/ir/README.md`), validates it, and emits Rust.
//!
//! The IR is a model with named vectors (labels, units, entry docs, and for
//! parameters their defaults), constant tables, and functions, each an SSA
//! instruction list over those vectors with column-major matrix outputs. The
//! emitter knows nothing of what the model means: it writes the typed layer
//! the metadata implies (index constants, labels, units, parameter structs,
//! shape constants), one flat, allocation-free `pub fn` per IR function over
//! fixed-size arrays (for a function with parameter inputs: a prepare step
//! for the parameter-only work, the per-call part, and its lane-wise
//! variant for many calls at once), calling a configurable `math` module for
//! transcendental functions, and a `#[cfg(test)]` module proving every float
//! literal round-trips bit for bit.
//!
//! ```
//! let json = r#"{
//!   "format": "dronegen-ir", "version": 3, "generator": "example",
//!   "casadi_version": "3.8.2", "model": "example", "doc": ["An example."],
//!   "vectors": [{"name": "input", "doc": "the input", "kind": "per_call",
//!                "labels": ["a"], "units": ["m"], "entry_docs": ["The length."],
//!                "constraints": ["positive"], "samples": [{"uniform": [0.1, 10.0]}]}],
//!   "constants": [],
//!   "functions": [{
//!     "name": "double", "doc": ["Twice x."],
//!     "inputs": [{"name": "x", "vector": "input"}],
//!     "outputs": [{"name": "y", "doc": "output", "rows": 1, "cols": 1,
//!                  "nonzeros": [{"row": 0, "col": 0, "value": 1}]}],
//!     "instructions": [{"op": "input", "input": 0, "index": 0},
//!                      {"op": "twice", "args": [0]}],
//!     "op_counts": {"total": 1, "by_op": {"twice": 1}}
//!   }]
//! }"#;
//! let ir = dronegen_emit::parse(json, "example.json")?;
//! let code = dronegen_emit::emit(&ir)?;
//! assert!(code.contains("pub fn double(x: &[f64; 1]) -> [f64; 1]"));
//! assert!(code.contains("let [x_a] = *x;"), "{code}");
//! assert!(code.contains("x_a * 2.0"), "{code}");
//! assert!(code.contains("pub const A: usize = 0;"));
//! assert_eq!(dronegen_emit::listing(&ir, "double")?.lines().nth(4), Some("t1 = twice(a)"));
//! assert!(dronegen_emit::symbolic(&ir, "double")?.contains("\ny[0] = 2*a\n"));
//! # Ok::<(), dronegen_emit::EmitError>(())
//! ```
//!
//! A build script parses each IR file with [`parse`], emits it with
//! [`emit_with`] and writes it with [`write_if_changed`] into `OUT_DIR`,
//! beside the [`module_index`] that includes them all; the crate
//! `include!`s the index. The emitted files have no inner attributes, only
//! items.
//!
//! For review and debugging: [`symbolic`] writes each output entry of a
//! function as an expression in the inputs' labels (the snapshots a model
//! edit is reviewed by), [`listing`] its SSA instruction by instruction.

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod error;
pub mod ir;

mod compiled;
mod eval;
mod hash;
mod listing;
mod literal;
mod lower;
mod names;
pub mod opt;
mod rust;
mod scalar;
mod symbolic;
mod typed;
mod validate;

use std::io;
use std::path::Path;

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

pub use compiled::Optimization;
pub use error::{EmitError, ErrorKind, Location};
pub use eval::evaluate;
pub use ir::Ir;
pub use scalar::Scalar;
pub use typed::{ParameterTypes, camel_case, parameter_struct_name};

/// How [`emit_with`] writes a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EmitOptions {
    /// Path of the module providing `sqrt`, `sin`, `pow`, `atan2`, ... (the
    /// libm names, `fn(f64) -> f64` or `fn(f64, f64) -> f64`), and
    /// `sin_cos(f64) -> (f64, f64)`, `sin_cos_lanes::<N>(&[f64; N]) ->
    /// ([f64; N], [f64; N])` and `sin_cos_lanes_inlined` (the same, always
    /// inlined: what functions with structural zeros and the lane-wise
    /// functions call), and the trait `Lanes<M, N>` the lane-wise functions
    /// read and write their calls' vectors through (`fn lane(&self, lane:
    /// usize) -> [f64; M]`, `fn set_lane(&mut self, lane: usize, [f64; M])`),
    /// as the generated code sees it. Default `crate::math`.
    pub math_path: String,
    /// The text placed before the code, verbatim except that `{file}` and
    /// `{model}` are replaced by the IR's file and model names, and that a
    /// line not starting with `//` gets `// ` put in front. Empty for none.
    /// Default: one line naming the IR file and `make generate`.
    pub header: String,
    /// The hand-written types of the parameter API (error, constraint,
    /// sampling range); without them, `set`, `check_entries`, `CONSTRAINTS`
    /// and `SAMPLES` are not generated (`get_mut` is).
    pub parameter_types: Option<ParameterTypes>,
    /// How much of the optimizing middle end runs. Default: all of it.
    pub optimization: Optimization,
    /// The type the functions and parameter structs compute in. Default
    /// `f64`. With `f32`, the math module's functions take and return
    /// `f32` (`sin_cos(f32) -> (f32, f32)`, ...), every literal is the IR's
    /// value rounded once, and each parameter struct also converts from
    /// and to the `f64` array (`from_f64`, `to_f64`).
    pub scalar: Scalar,
}

/// The default [`EmitOptions::header`], before `{file}` and `{model}` are
/// replaced.
pub const DEFAULT_HEADER: &str = "// @generated by dronegen-emit from {file} (model `{model}`); \
     do not edit: change codegen/ and run `make generate`.";

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions {
            math_path: "crate::math".to_owned(),
            header: DEFAULT_HEADER.to_owned(),
            parameter_types: None,
            optimization: Optimization::default(),
            scalar: Scalar::F64,
        }
    }
}

/// Parses an IR file and checks every rule of the format: the only way to
/// get an [`Ir`], so every [`Ir`] is valid and nothing downstream checks
/// again.
///
/// `file` is a display name such as `generated/ir/quadrotor.json`: it names
/// the file in errors and in the header of the emitted code.
///
/// # Errors
///
/// An [`EmitError`] naming the file and, where it applies, the function and
/// the instruction (or output, vector, line and column), of kind
/// [`ErrorKind::Json`] for text that is not JSON of the IR's shape,
/// [`ErrorKind::UnsupportedFormat`] / [`ErrorKind::UnsupportedVersion`] for
/// another format, or the kind of the broken rule.
pub fn parse(json: &str, file: &str) -> Result<Ir, EmitError> {
    // Format and version first, so that a file of another version is
    // reported as such rather than as an unknown field.
    let header: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(json).map_err(|e| json_error(file, &e))?;
    let found = |key: &str| {
        header
            .get(key)
            .map_or_else(|| "missing".to_owned(), ToString::to_string)
    };
    if header.get("format").and_then(serde_json::Value::as_str) != Some(ir::FORMAT) {
        return Err(EmitError::new(
            Location::file(file),
            ErrorKind::UnsupportedFormat,
            format!(
                "unsupported format {} (expected \"{}\")",
                found("format"),
                ir::FORMAT
            ),
        ));
    }
    if header.get("version").and_then(serde_json::Value::as_u64) != Some(ir::VERSION) {
        return Err(EmitError::new(
            Location::file(file),
            ErrorKind::UnsupportedVersion,
            format!(
                "unsupported IR version {} (this emitter reads version {})",
                found("version"),
                ir::VERSION
            ),
        ));
    }
    let raw: ir::RawIr = serde_json::from_str(json).map_err(|e| json_error(file, &e))?;
    validate::validate(raw, file)
}

fn json_error(file: &str, error: &serde_json::Error) -> EmitError {
    let (line, column) = (error.line(), error.column());
    let text = error.to_string();
    let suffix = format!(" at line {line} column {column}");
    let message = text.strip_suffix(&suffix).unwrap_or(&text).to_owned();
    EmitError::new(
        Location::file(file).item(format!("line {line}, column {column}")),
        ErrorKind::Json,
        message,
    )
}

/// Emits the whole module file for `ir` with [`EmitOptions::default`].
///
/// # Errors
///
/// Any error of [`emit_with`].
pub fn emit(ir: &Ir) -> Result<String, EmitError> {
    emit_with(ir, &EmitOptions::default())
}

/// Emits the whole module file for `ir`: the header, the typed layer (a
/// module per vector with index constants, labels, units and constant
/// tables; a struct per parameter vector; shape constants), one `pub fn` per
/// function in file order, and a `#[cfg(test)]` module checking the float
/// literals; formatted with prettyplease. The same IR and options always give
/// the same text. The file has no inner attributes, only items: include it
/// inside a `mod` (see [`module_index`]).
///
/// # Errors
///
/// [`ErrorKind::Options`] for a math path or error path that does not parse;
/// [`ErrorKind::Format`] if the emitted tokens do not parse (an emitter
/// bug). Names that would clash with the emitter's own (an input named like
/// a local) are rejected by [`parse`] already.
pub fn emit_with(ir: &Ir, options: &EmitOptions) -> Result<String, EmitError> {
    let file = ir.file();
    let mut emitter = rust::Emitter::new(file, &options.math_path, options.scalar)?;
    let mut tokens = TokenStream::new();
    let mut literals = Vec::new();
    tokens.extend(typed::typed_layer(
        ir,
        options.parameter_types.as_ref(),
        &mut typed::Literals {
            file,
            bits: &mut literals,
            scalar: options.scalar,
        },
    )?);
    for function in ir.functions() {
        let compiled = compiled::Compiled::new(function, options.optimization);
        tokens.extend(emitter.function(&compiled)?);
    }
    for bits in literals {
        emitter.remember(bits);
    }
    tokens.extend(emitter.literal_test()?);
    let code = rust::format_file(file, tokens)?;

    let mut text = String::new();
    let header = options
        .header
        .replace("{file}", file)
        .replace("{model}", ir.model());
    for line in header.lines() {
        push_comment(&mut text, line);
    }
    if !text.is_empty() {
        text.push('\n');
    }
    text.push_str(&code);
    Ok(text)
}

/// The Rust items that pull the emitted files of `irs` into a crate, for a
/// build script to write next to them in `OUT_DIR`: one `pub mod MODEL` per
/// IR, documented with the model's doc lines, including `OUT_DIR/MODEL.rs`.
/// Sorted by model name.
///
/// # Errors
///
/// [`ErrorKind::Format`] if the emitted tokens do not parse (an emitter bug).
pub fn module_index(irs: &[&Ir]) -> Result<String, EmitError> {
    module_index_for(irs, Scalar::F64)
}

/// [`module_index`] of the files emitted in `scalar`: `OUT_DIR/MODEL.rs`
/// in `f64`, `OUT_DIR/MODEL_f32.rs` in `f32` (each under `pub mod MODEL`).
///
/// # Errors
///
/// As [`module_index`].
pub fn module_index_for(irs: &[&Ir], scalar: Scalar) -> Result<String, EmitError> {
    let mut sorted: Vec<&&Ir> = irs.iter().collect();
    sorted.sort_by_key(|ir| ir.model());
    let mut tokens = TokenStream::new();
    for ir in sorted {
        let module = format_ident!("{}", ir.model());
        let mut doc = ir.doc().to_vec();
        doc.push(String::new());
        doc.push(format!(
            "Generated from `{}` by `dronegen-emit`.",
            ir.file()
        ));
        let doc = rust::doc_attrs(&doc);
        let path = format!("/{}.rs", emitted_file_stem(ir, scalar));
        tokens.extend(quote! {
            #doc
            pub mod #module {
                include!(concat!(env!("OUT_DIR"), #path));
            }
        });
    }
    let mut text =
        String::from("// @generated by dronegen-emit: one module per IR file; do not edit.\n\n");
    text.push_str(&rust::format_file("<module index>", tokens)?);
    Ok(text)
}

/// The name, without `.rs`, of the file [`module_index_for`] includes for
/// `ir` in `scalar`: `MODEL` in `f64`, `MODEL_f32` in `f32`.
#[must_use]
pub fn emitted_file_stem(ir: &Ir, scalar: Scalar) -> String {
    match scalar {
        Scalar::F64 => ir.model().to_owned(),
        Scalar::F32 => format!("{}_f32", ir.model()),
    }
}

fn push_comment(text: &mut String, line: &str) {
    if line.starts_with("//") {
        text.push_str(line);
    } else if line.is_empty() {
        text.push_str("//");
    } else {
        text.push_str("// ");
        text.push_str(line);
    }
    text.push('\n');
}

fn find_function<'a>(ir: &'a Ir, function: &str) -> Result<&'a ir::Function, EmitError> {
    ir.function(function).ok_or_else(|| {
        let available: Vec<&str> = ir.functions().iter().map(ir::Function::name).collect();
        EmitError::new(
            Location::file(ir.file()),
            ErrorKind::UnknownFunction,
            format!(
                "no function `{function}` (the file has: {})",
                available.join(", ")
            ),
        )
    })
}

/// Emits one function of `ir`, formatted, without header or literal test
/// (for snapshots), with the default math path.
///
/// # Errors
///
/// [`ErrorKind::UnknownFunction`] if `ir` has no function `function`, and
/// any error of [`emit_with`].
pub fn emit_function(ir: &Ir, function: &str) -> Result<String, EmitError> {
    emit_function_with(ir, function, &EmitOptions::default())
}

/// [`emit_function`] with `options`' math path and optimization.
///
/// # Errors
///
/// As [`emit_function`].
pub fn emit_function_with(
    ir: &Ir,
    function: &str,
    options: &EmitOptions,
) -> Result<String, EmitError> {
    let found = find_function(ir, function)?;
    let file = ir.file();
    let mut emitter = rust::Emitter::new(file, &options.math_path, options.scalar)?;
    let compiled = compiled::Compiled::new(found, options.optimization);
    let tokens = emitter.function(&compiled)?;
    rust::format_file(file, tokens)
}

/// The instruction listing of one function of `ir`, for debugging: its doc,
/// its inputs with their labels, one line per non-input instruction (inputs
/// written by label, other values as `t{id}`, `+ - * /` infix, the rest as
/// calls, constants in shortest round-trip form, values no output needs
/// marked `# unused`), each structural non-zero of each output, and the op
/// counts:
///
/// ```text
/// example::f
///   Doc line.
/// inputs:
///   x[2]: a b
/// t1 = sin(a)
/// t3 = t1 * b
/// t4 = twice(a)
/// t5 = 3.0
/// outputs:
///   y[0] = t3
///   y[1] = t4
///   y[2] = 3.0
/// ops: total 3: mul 1, sin 1, twice 1
/// ```
///
/// # Errors
///
/// [`ErrorKind::UnknownFunction`] if `ir` has no function `function`.
pub fn listing(ir: &Ir, function: &str) -> Result<String, EmitError> {
    let found = find_function(ir, function)?;
    Ok(listing::function_listing(ir, found))
}

/// The compiled listing of one function of `ir`: the statements the
/// generated Rust is printed from (with `options`' optimization), the
/// prepare step's and the per-call ones, each value under its local name,
/// each store after the statement computing its value.
///
/// # Errors
///
/// [`ErrorKind::UnknownFunction`] if `ir` has no function `function`.
pub fn compiled_listing(
    ir: &Ir,
    function: &str,
    options: &EmitOptions,
) -> Result<String, EmitError> {
    let found = find_function(ir, function)?;
    let compiled = compiled::Compiled::new(found, options.optimization);
    Ok(listing::compiled_listing(ir, &compiled))
}

/// The symbolic view of one function of `ir`, the review surface of a model
/// edit: the function's name, the first line of its doc, its inputs with
/// their labels (parameter vectors marked), the op counts (as derived, and
/// per call and once per model after the optimizing middle end), then every
/// structural non-zero of every output on its own line, column by column,
/// labelled by row and column (`xdot[w]`, `A[q, p]`; indices where the
/// output has no labels), as an infix expression in the inputs' labels with
/// the fewest parentheses that keep the tree.
///
/// A subexpression of four or more operations that an entry uses twice or
/// more is defined once, on an indented line under the entry, and named
/// there by a short hash of its own structure (`sc54`); definitions are
/// listed in order of first appearance. An entry's text therefore depends
/// only on its own expression, and a model edit changes exactly the entries
/// it touches, without renaming anything else.
///
/// ```text
/// example::f
///   Doc line.
/// inputs:
///   x: a b
///   k (parameter): m
/// ops as derived: total 6: cos 1, div 1, mul 2, sin 1, sub 1
/// ops per call, optimized: total 6: cos 1, mul 3, sin 1, sub 1
/// ops once per model, optimized: total 1: recip 1; prepared values: 2
///
/// y (2x1, 2 non-zeros, column by column): the output
/// y[first] = (sc54 - b)*sc54
///     sc54 = sin(a)*cos(b)/m
/// y[second] = m
/// ```
///
/// # Errors
///
/// [`ErrorKind::UnknownFunction`] if `ir` has no function `function`.
pub fn symbolic(ir: &Ir, function: &str) -> Result<String, EmitError> {
    let found = find_function(ir, function)?;
    let compiled = compiled::Compiled::new(found, Optimization::Full);
    Ok(symbolic::function_view(ir, &compiled))
}

/// Writes `contents` to `path` unless the file already holds exactly that,
/// creating missing parent folders; returns whether it wrote. Leaving an
/// unchanged file alone keeps its modification time, so nothing downstream
/// rebuilds.
///
/// # Errors
///
/// Any I/O error creating the folders or writing the file.
pub fn write_if_changed(path: &Path, contents: &str) -> io::Result<bool> {
    if let Ok(existing) = std::fs::read(path) {
        if existing == contents.as_bytes() {
            return Ok(false);
        }
    }
    if let Some(parent) = path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent)?;
        }
    }
    std::fs::write(path, contents)?;
    Ok(true)
}
