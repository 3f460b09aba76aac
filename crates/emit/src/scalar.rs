//! The floating-point type the emitted code computes in.
//!
//! One IR gives the same functions in either precision: the optimized
//! program, the statements and their order are the same; only the type
//! named in signatures and locals, and the literals, differ. A literal of
//! the `f32` code is the IR's `f64` value rounded once to nearest (a value
//! the optimizer folded is folded in `f64` first, then rounded once).

use proc_macro2::TokenStream;
use quote::quote;

use crate::literal;

/// The type of every value of the emitted functions and of the parameter
/// structs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scalar {
    /// Double precision: the reference, what the IR's values are.
    #[default]
    F64,
    /// Single precision, for targets with only a single-precision FPU
    /// (Cortex-M4F/M7 flight controllers).
    F32,
}

impl Scalar {
    /// `f64` or `f32`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scalar::F64 => "f64",
            Scalar::F32 => "f32",
        }
    }

    /// The type, as tokens.
    pub(crate) fn ty(self) -> TokenStream {
        match self {
            Scalar::F64 => quote!(f64),
            Scalar::F32 => quote!(f32),
        }
    }

    /// The Rust expression of the IR value with bits `bits` in this type:
    /// exactly the value in `f64`, the value rounded once to nearest in `f32`.
    pub(crate) fn literal(self, bits: u64) -> String {
        match self {
            Scalar::F64 => literal::rust_expr(bits),
            Scalar::F32 => literal::rust_expr_f32(Self::round(bits)),
        }
    }

    /// The bits, in this type, of the IR value with bits `bits` (as a `u64`;
    /// an `f32`'s in the low 32).
    pub(crate) fn bits(self, bits: u64) -> u64 {
        match self {
            Scalar::F64 => bits,
            Scalar::F32 => u64::from(Self::round(bits)),
        }
    }

    /// The hex literal of [`Self::bits`], as the bits type's literal.
    pub(crate) fn bits_literal(self, bits: u64) -> String {
        match self {
            Scalar::F64 => literal::hex_u64(bits),
            Scalar::F32 => literal::hex_u32(Self::round(bits)),
        }
    }

    /// `u64` or `u32`: the type of `to_bits()`.
    pub(crate) fn bits_ty(self) -> TokenStream {
        match self {
            Scalar::F64 => quote!(u64),
            Scalar::F32 => quote!(u32),
        }
    }

    /// The `f32` bits of the `f64` value with bits `bits`, rounded to nearest.
    #[allow(clippy::cast_possible_truncation)] // the rounding is the point
    fn round(bits: u64) -> u32 {
        (f64::from_bits(bits) as f32).to_bits()
    }
}
