//! The `c_api` benchmarks compute the typed model's numbers, bit for bit,
//! at every point of the ring they cycle through: the C library's
//! `dronegen_quadrotor_dynamics`, `_jacobians_into` (the entries of `A`
//! and `B` at their patterns) and `_step_and_jacobians`, and `_f32`'s `f`.

use drone_dynamics::{Model, Quadrotor};
use dronegen_bench::operating_point::{Ring, RingF32};
use dronegen_bench::{CapiQuadrotor, CapiQuadrotorF32, OperatingPoint};
use dronegen_capi::{DRONEGEN_QUADROTOR_A_NNZ, DRONEGEN_QUADROTOR_B_NNZ};

fn bits<T: Copy + Into<f64>>(values: &[T]) -> Vec<u64> {
    values.iter().map(|&v| v.into().to_bits()).collect()
}

/// The entries of the dense column-major `dense` (`rows` rows) at a pattern.
fn at_pattern(dense: &[f64], rows: usize, colind: &[u16], row: &[u16]) -> Vec<f64> {
    let mut out = Vec::new();
    for (col, range) in colind.windows(2).enumerate() {
        for k in usize::from(range[0])..usize::from(range[1]) {
            out.push(dense[usize::from(row[k]) + rows * col]);
        }
    }
    out
}

#[test]
fn the_c_library_computes_the_models_numbers() {
    let point = OperatingPoint::new();
    let model = &point.model;
    let capi = CapiQuadrotor::new(&point.param_array()).expect("the C library's quadrotor");
    for (x, u) in Ring::new().points() {
        let mut f = [0.0; 12];
        capi.dynamics(x, u, &mut f).expect("the C call");
        assert_eq!(bits(&f), bits(&model.dynamics(x, u)), "f at {x:?}");
        let (mut a_nz, mut b_nz) = (
            [0.0; DRONEGEN_QUADROTOR_A_NNZ],
            [0.0; DRONEGEN_QUADROTOR_B_NNZ],
        );
        capi.jacobian_nonzeros(x, u, &mut a_nz, &mut b_nz)
            .expect("the C call");
        let (a, b) = model.jacobians(x, u);
        let want_a = at_pattern(&a, 12, Quadrotor::A_COLIND, Quadrotor::A_ROW);
        let want_b = at_pattern(&b, 12, Quadrotor::B_COLIND, Quadrotor::B_ROW);
        assert_eq!(bits(&a_nz), bits(&want_a), "A at {x:?}");
        assert_eq!(bits(&b_nz), bits(&want_b), "B at {x:?}");
        let (mut x_next, mut ff, mut g) = ([0.0; 12], [0.0; 144], [0.0; 48]);
        capi.step_and_jacobians(x, u, 0.01, &mut x_next, &mut ff, &mut g)
            .expect("the C call");
        let (want_x, want_f, want_g) = model.step_and_jacobians(x, u, 0.01);
        assert_eq!(bits(&x_next), bits(&want_x), "x_next at {x:?}");
        assert_eq!(bits(&ff), bits(&want_f), "F at {x:?}");
        assert_eq!(bits(&g), bits(&want_g), "G at {x:?}");
    }
    let model = point.model_f32();
    let capi = CapiQuadrotorF32::new(&point.param_array()).expect("the C library's quadrotor");
    for (x, u) in RingF32::new().points() {
        let mut f = [0.0_f32; 12];
        capi.dynamics(x, u, &mut f).expect("the C call");
        assert_eq!(bits(&f), bits(&model.dynamics(x, u)), "f32 f at {x:?}");
    }
}
