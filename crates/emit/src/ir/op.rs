//! [`Op`], every IR operation with operands: its IR name, its arity, and
//! the lookup by name.

use std::fmt;

macro_rules! ops {
    ($($(#[$doc:meta])* $variant:ident = $name:literal, $arity:literal;)*) => {
        /// An operation with operands: every IR op except `input` and `const`.
        ///
        /// Names are CasADi's operation names, lower case, without `OP_`.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Op {
            $(
                $(#[$doc])*
                $variant,
            )*
        }

        impl Op {
            /// Every op, in the order of the IR README.
            pub const ALL: &'static [Op] = &[$(Op::$variant),*];

            /// The IR name of the op (`add`, `cos`, ...).
            #[must_use]
            pub const fn name(self) -> &'static str {
                match self {
                    $(Op::$variant => $name,)*
                }
            }

            /// The number of operands.
            #[must_use]
            pub const fn arity(self) -> usize {
                match self {
                    $(Op::$variant => $arity,)*
                }
            }

            /// The op with IR name `name`; `None` for an unknown name and
            /// for `input` and `const`, which are not [`Op`]s.
            #[must_use]
            pub fn from_name(name: &str) -> Option<Op> {
                match name {
                    $($name => Some(Op::$variant),)*
                    _ => None,
                }
            }
        }
    };
}

ops! {
    /// `a + b`
    Add = "add", 2;
    /// `a - b`
    Sub = "sub", 2;
    /// `a * b`
    Mul = "mul", 2;
    /// `a / b`
    Div = "div", 2;
    /// `-a`
    Neg = "neg", 1;
    /// `a * a`
    Sq = "sq", 1;
    /// `2 * a`
    Twice = "twice", 1;
    /// `1 / a`
    Inv = "inv", 1;
    /// Square root.
    Sqrt = "sqrt", 1;
    /// Natural exponential.
    Exp = "exp", 1;
    /// Natural logarithm.
    Log = "log", 1;
    /// Sine (radians).
    Sin = "sin", 1;
    /// Cosine (radians).
    Cos = "cos", 1;
    /// Tangent (radians).
    Tan = "tan", 1;
    /// Arcsine.
    Asin = "asin", 1;
    /// Arccosine.
    Acos = "acos", 1;
    /// Arctangent.
    Atan = "atan", 1;
    /// Hyperbolic sine.
    Sinh = "sinh", 1;
    /// Hyperbolic cosine.
    Cosh = "cosh", 1;
    /// Hyperbolic tangent.
    Tanh = "tanh", 1;
    /// Absolute value.
    Fabs = "fabs", 1;
    /// `-1`, `0` or `1`; a zero keeps its sign, NaN stays NaN.
    Sign = "sign", 1;
    /// Round down.
    Floor = "floor", 1;
    /// Round up.
    Ceil = "ceil", 1;
    /// `a^b`, real power.
    Pow = "pow", 2;
    /// `a^b` where `b` is a constant.
    Constpow = "constpow", 2;
    /// `atan2(a, b)`, `a` = y, `b` = x.
    Atan2 = "atan2", 2;
    /// Minimum (the number if the other is NaN).
    Fmin = "fmin", 2;
    /// Maximum (the number if the other is NaN).
    Fmax = "fmax", 2;
    /// Magnitude of `a`, sign of `b`.
    Copysign = "copysign", 2;
    /// `sqrt(a^2 + b^2)`.
    Hypot = "hypot", 2;
}

impl fmt::Display for Op {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
