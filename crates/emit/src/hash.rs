//! The structural hash: FNV-1a, fixed so that everything named or ordered
//! by it is the same on every platform and in every build. Three users
//! frame their input differently and must keep doing so (the hash values
//! name the locals of the emitted Rust, order the factors of products and
//! name the symbolic view's definitions; a change of framing renames or
//! reorders the output):
//!
//! - the Rust printer's value locals (`t_` and six hex digits), hashing an
//!   expression's op name, call name and operands' hashes, inputs by the
//!   name of the local they are read into;
//! - the products' canonical order ([`crate::opt`]'s shapes), hashing a
//!   tag and 64-bit words;
//! - the symbolic view's names, hashing tagged byte strings each followed
//!   by `0xff`, and finishing with [`finish`].

/// FNV-1a's offset basis, the state before any byte.
pub(crate) const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a's prime.
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a over `bytes`, continuing from `state`.
pub(crate) fn fnv(mut state: u64, bytes: &[u8]) -> u64 {
    for &byte in bytes {
        state ^= u64::from(byte);
        state = state.wrapping_mul(PRIME);
    }
    state
}

/// splitmix64's finalizer: leading hex digits that depend on every bit of
/// `state`.
pub(crate) fn finish(state: u64) -> u64 {
    let mut z = state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
