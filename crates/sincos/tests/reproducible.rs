//! The results are the same bits whatever the build: a checksum of 300 000
//! `sin_cos` results, pinned, and one of `sin_cos_f32`'s. It holds in debug and release and with
//! `RUSTFLAGS="-C target-cpu=native"` (FMA, AVX2, AVX-512 on the machine this
//! was pinned on), because the crate is plain multiplications and additions.
//! Should it fail after a deliberate change of the algorithm or its
//! constants, re-pin the printed value.

mod common;

use common::Rng;
use dronegen_sincos::{sin_cos, sin_cos_f32, sin_cos_lanes, sin_cos_lanes_f32};

/// FNV-1a over the little-endian bytes of each word.
fn fnv1a(hash: &mut u64, word: u64) {
    for byte in word.to_le_bytes() {
        *hash ^= u64::from(byte);
        *hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
}

fn inputs() -> Vec<f64> {
    let mut rng = Rng::new(42);
    let mut xs = Vec::with_capacity(300_000);
    for _ in 0..100_000 {
        xs.push(rng.uniform(-4.0 * std::f64::consts::PI, 4.0 * std::f64::consts::PI));
    }
    for _ in 0..100_000 {
        xs.push(rng.log_uniform_signed(1e-300, 2e5)); // the fast path and past it
    }
    for _ in 0..100_000 {
        xs.push(rng.log_uniform_signed(1e5, f64::MAX)); // mostly the fallback
    }
    xs
}

const PINNED: u64 = 0xdfdc_7d7c_061c_22e1;

#[test]
fn checksum_of_results_is_pinned() {
    let mut scalar = 0xcbf2_9ce4_8422_2325;
    let mut lanes = 0xcbf2_9ce4_8422_2325;
    let xs = inputs();
    for &x in &xs {
        let (s, c) = sin_cos(x);
        fnv1a(&mut scalar, s.to_bits());
        fnv1a(&mut scalar, c.to_bits());
    }
    for chunk in xs.chunks_exact(8) {
        let (s, c) = sin_cos_lanes::<8>(chunk.try_into().expect("chunks of 8"));
        for (s, c) in s.iter().zip(&c) {
            fnv1a(&mut lanes, s.to_bits());
            fnv1a(&mut lanes, c.to_bits());
        }
    }
    println!("checksum {scalar:#018x}");
    assert_eq!(scalar, lanes, "lanes and scalar differ");
    assert_eq!(scalar, PINNED, "results changed: checksum {scalar:#018x}");
}

const PINNED_F32: u64 = 0x78e9_a789_e9cf_c140;

/// The same for `sin_cos_f32` and `sin_cos_lanes_f32`, on the inputs rounded
/// to `f32`.
#[test]
fn checksum_of_f32_results_is_pinned() {
    let mut scalar = 0xcbf2_9ce4_8422_2325;
    let mut lanes = 0xcbf2_9ce4_8422_2325;
    let xs: Vec<f32> = inputs().iter().map(|&x| x as f32).collect();
    for &x in &xs {
        let (s, c) = sin_cos_f32(x);
        fnv1a(
            &mut scalar,
            u64::from(s.to_bits()) << 32 | u64::from(c.to_bits()),
        );
    }
    for chunk in xs.chunks_exact(8) {
        let (s, c) = sin_cos_lanes_f32::<8>(chunk.try_into().expect("chunks of 8"));
        for (s, c) in s.iter().zip(&c) {
            fnv1a(
                &mut lanes,
                u64::from(s.to_bits()) << 32 | u64::from(c.to_bits()),
            );
        }
    }
    println!("checksum {scalar:#018x}");
    assert_eq!(scalar, lanes, "lanes and scalar differ");
    assert_eq!(
        scalar, PINNED_F32,
        "results changed: checksum {scalar:#018x}"
    );
}
