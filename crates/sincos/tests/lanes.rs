//! `sin_cos_lanes` (and `sin_cos_lanes_inlined`) is `sin_cos` lane by lane, and `sin`, `cos` are its halves,
//! bit for bit, whatever mixes of fast-path and fallback lanes; the same for
//! `sin_cos_lanes_f32` (and `sin_cos_lanes_inlined_f32`) and `sin_cos_f32`.

mod common;

use common::{Rng, nearest_multiple_of_half_pi};
use dronegen_sincos::{
    FAST_PATH_BOUND, FAST_PATH_BOUND_F32, cos, sin, sin_cos, sin_cos_f32, sin_cos_lanes,
    sin_cos_lanes_f32, sin_cos_lanes_inlined, sin_cos_lanes_inlined_f32,
};

/// Some of everything: ordinary angles, multiples of pi/2, tiny and huge
/// arguments, zeros, NaN and infinities, the fast-path bound.
fn mixed(rng: &mut Rng) -> f64 {
    match rng.next_u64() % 16 {
        0 => rng.log_uniform_signed(1e10, f64::MAX),
        1 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0][rng.next_u64() as usize % 5],
        2 => f64::from_bits(rng.next_u64() & ((1 << 52) - 1)),
        3 => nearest_multiple_of_half_pi((rng.next_u64() % 2_000_001) as i64 - 1_000_000),
        4 => FAST_PATH_BOUND * [1.0, -1.0][rng.next_u64() as usize % 2],
        5 => FAST_PATH_BOUND.next_up(),
        6 => rng.log_uniform_signed(1e-300, 1e6),
        _ => rng.uniform(-10.0, 10.0),
    }
}

fn check_lanes<const N: usize>(rng: &mut Rng, rounds: usize) {
    for _ in 0..rounds {
        let mut x = [0.0; N];
        for xi in &mut x {
            *xi = mixed(rng);
        }
        // also all-fast arrays, which skip the fallback pass
        if rng.next_u64() % 2 == 0 {
            for xi in &mut x {
                *xi = rng.uniform(-7.0, 7.0);
            }
        }
        let (s, c) = sin_cos_lanes(&x);
        // The always-inlined form: the same bits in its caller's code.
        let (si, ci) = sin_cos_lanes_inlined(&x);
        for i in 0..N {
            assert_eq!(
                (si[i].to_bits(), ci[i].to_bits()),
                (s[i].to_bits(), c[i].to_bits()),
                "N = {N}, lane {i}: inlined, at {:e}",
                x[i]
            );
            let (es, ec) = sin_cos(x[i]);
            assert_eq!(
                s[i].to_bits(),
                es.to_bits(),
                "N = {N}, lane {i}: sin({:e})",
                x[i]
            );
            assert_eq!(
                c[i].to_bits(),
                ec.to_bits(),
                "N = {N}, lane {i}: cos({:e})",
                x[i]
            );
        }
    }
}

#[test]
fn lanes_equal_scalar_bit_for_bit() {
    let mut rng = Rng::new(10);
    check_lanes::<0>(&mut rng, 1);
    check_lanes::<1>(&mut rng, 20_000);
    check_lanes::<2>(&mut rng, 10_000);
    check_lanes::<3>(&mut rng, 10_000);
    check_lanes::<4>(&mut rng, 10_000);
    check_lanes::<7>(&mut rng, 5_000);
    check_lanes::<8>(&mut rng, 5_000);
    check_lanes::<16>(&mut rng, 2_000);
    check_lanes::<1024>(&mut rng, 100);
}

#[test]
fn sin_and_cos_are_the_halves_of_sin_cos() {
    let mut rng = Rng::new(11);
    for _ in 0..200_000 {
        let x = mixed(&mut rng);
        let (s, c) = sin_cos(x);
        assert_eq!(sin(x).to_bits(), s.to_bits(), "sin({x:e})");
        assert_eq!(cos(x).to_bits(), c.to_bits(), "cos({x:e})");
    }
}

/// Some of everything in `f32`: ordinary angles, multiples of pi/2, tiny,
/// subnormal and huge arguments, zeros, NaN and infinities, the bound.
fn mixed_f32(rng: &mut Rng) -> f32 {
    match rng.next_u64() % 16 {
        0 => rng.log_uniform_signed(1e4, f64::from(f32::MAX)) as f32,
        1 => [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 0.0, -0.0][rng.next_u64() as usize % 5],
        2 => f32::from_bits(rng.next_u64() as u32 & 0x807f_ffff),
        3 => (nearest_multiple_of_half_pi((rng.next_u64() % 5217) as i64 - 2608)) as f32,
        4 => FAST_PATH_BOUND_F32 * [1.0, -1.0][rng.next_u64() as usize % 2],
        5 => FAST_PATH_BOUND_F32.next_up() * [1.0, -1.0][rng.next_u64() as usize % 2],
        6 => rng.log_uniform_signed(1e-40, 4096.0) as f32,
        7 => rng.uniform(-0.785, 0.785) as f32,
        _ => rng.uniform(-10.0, 10.0) as f32,
    }
}

fn check_lanes_f32<const N: usize>(rng: &mut Rng, rounds: usize) {
    for _ in 0..rounds {
        let mut x = [0.0; N];
        for xi in &mut x {
            *xi = mixed_f32(rng);
        }
        // also all-fast arrays, which skip the fallback pass, and all-small
        // ones, which take the short path throughout
        match rng.next_u64() % 4 {
            0 | 1 => x
                .iter_mut()
                .for_each(|xi| *xi = rng.uniform(-7.0, 7.0) as f32),
            2 => x
                .iter_mut()
                .for_each(|xi| *xi = rng.uniform(-0.785, 0.785) as f32),
            _ => {}
        }
        let (s, c) = sin_cos_lanes_f32(&x);
        let (si, ci) = sin_cos_lanes_inlined_f32(&x);
        for i in 0..N {
            let (es, ec) = sin_cos_f32(x[i]);
            let expected = (es.to_bits(), ec.to_bits());
            assert_eq!(
                (s[i].to_bits(), c[i].to_bits()),
                expected,
                "N = {N}, lane {i}: sin_cos_f32({:e})",
                x[i]
            );
            assert_eq!(
                (si[i].to_bits(), ci[i].to_bits()),
                expected,
                "N = {N}, lane {i}: inlined, at {:e}",
                x[i]
            );
        }
    }
}

#[test]
fn lanes_f32_equal_scalar_bit_for_bit() {
    let mut rng = Rng::new(12);
    check_lanes_f32::<0>(&mut rng, 1);
    check_lanes_f32::<1>(&mut rng, 20_000);
    check_lanes_f32::<2>(&mut rng, 10_000);
    check_lanes_f32::<3>(&mut rng, 10_000);
    check_lanes_f32::<4>(&mut rng, 10_000);
    check_lanes_f32::<7>(&mut rng, 5_000);
    check_lanes_f32::<8>(&mut rng, 5_000);
    check_lanes_f32::<16>(&mut rng, 2_000);
    check_lanes_f32::<1024>(&mut rng, 100);
}
