//! The structural hash: FNV-1a, fixed so that everything named or ordered
//! by it is the same on every platform and in every build. Two users
//! frame their input differently and must keep doing so (the hash values
//! order the factors of products and name the symbolic view's
//! definitions; a change of framing renames or reorders the output):
//!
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
