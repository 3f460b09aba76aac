//! The Jacobians' sparsity patterns of the `Model` trait (`A_COLIND`,
//! `A_ROW`, `B_COLIND`, `B_ROW`, what the C library's `_jacobians_into`
//! orders its non-zeros by): well formed, the IR's structural non-zeros
//! of `jacobians`, and complete: at random points every entry outside the
//! pattern is exactly zero in the dense Jacobian, and the central finite
//! difference of `dynamics` there is zero to rounding.

use drone_dynamics::{MODELS, Model, Multirotor, TypeVisitor, visit_model_type};
use dronegen_tests::rng::SplitMix64;
use dronegen_tests::sampling;

/// The `(row, col)` of each entry of a compressed-column pattern, checked
/// to be well formed for `rows x cols`.
fn positions(
    what: &str,
    rows: usize,
    cols: usize,
    colind: &[u16],
    row: &[u16],
) -> Vec<(usize, usize)> {
    assert_eq!(
        colind.len(),
        cols + 1,
        "{what}: colind has cols + 1 entries"
    );
    assert_eq!(colind[0], 0, "{what}: colind starts at 0");
    assert_eq!(
        usize::from(colind[cols]),
        row.len(),
        "{what}: colind ends at nnz"
    );
    let mut out = Vec::new();
    for (col, range) in colind.windows(2).enumerate() {
        assert!(
            range[0] <= range[1],
            "{what}: colind decreases at column {col}"
        );
        let rows_of: Vec<usize> = row[usize::from(range[0])..usize::from(range[1])]
            .iter()
            .map(|&r| usize::from(r))
            .collect();
        assert!(
            rows_of.windows(2).all(|w| w[0] < w[1]) && rows_of.iter().all(|&r| r < rows),
            "{what}: the rows of column {col} are not increasing and in range: {rows_of:?}"
        );
        out.extend(rows_of.into_iter().map(|r| (r, col)));
    }
    out
}

struct Patterns;

impl Patterns {
    fn check<M: Model>(inputs: impl Fn(&M, &mut SplitMix64) -> M::Input) {
        let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
        let a_at = positions(&format!("{} A", M::NAME), nx, nx, M::A_COLIND, M::A_ROW);
        let b_at = positions(&format!("{} B", M::NAME), nx, nu, M::B_COLIND, M::B_ROW);
        let ir = dronegen_tests::ir::load(M::NAME);
        assert_eq!(
            a_at,
            dronegen_tests::ir::nonzero_positions(&ir, "jacobians", "A"),
            "{} A",
            M::NAME
        );
        assert_eq!(
            b_at,
            dronegen_tests::ir::nonzero_positions(&ir, "jacobians", "B"),
            "{} B",
            M::NAME
        );

        let model = M::new(M::Params::default()).expect("the defaults are valid");
        let mut rng = SplitMix64::new(0x5ba7_0025);
        for _ in 0..50 {
            let x = M::from_euler_state(&dronegen_tests::sampling::state(&mut rng));
            let u = inputs(&model, &mut rng);
            let (a, b) = model.jacobians(&x, &u);
            for (matrix, dense, at, cols) in
                [("A", a.as_ref(), &a_at, nx), ("B", b.as_ref(), &b_at, nu)]
            {
                for col in 0..cols {
                    // d f / d (column's variable), by central differences of `dynamics`.
                    let (mut xp, mut xm, mut up, mut um) = (x, x, u, u);
                    let h = if matrix == "A" {
                        let h = 1e-6 * (1.0 + x.as_ref()[col].abs());
                        xp.as_mut()[col] += h;
                        xm.as_mut()[col] -= h;
                        h
                    } else {
                        let h = 1e-6 * (1.0 + u.as_ref()[col].abs());
                        up.as_mut()[col] += h;
                        um.as_mut()[col] -= h;
                        h
                    };
                    let (fp, fm) = (model.dynamics(&xp, &up), model.dynamics(&xm, &um));
                    for row in (0..nx).filter(|&r| !at.contains(&(r, col))) {
                        let value = dense[row + nx * col];
                        assert!(
                            value.to_bits() == 0,
                            "{} {matrix}[{row}, {col}] is outside the pattern but {value} at x = {x:?}, u = {u:?}",
                            M::NAME
                        );
                        let (p, m) = (fp.as_ref()[row], fm.as_ref()[row]);
                        let difference = (p - m) / (2.0 * h);
                        let allowed = 1e-7 * (1.0 + p.abs() + m.abs());
                        assert!(
                            difference.abs() <= allowed,
                            "{} {matrix}[{row}, {col}] is outside the pattern, but f moves with it: finite difference {difference}",
                            M::NAME
                        );
                    }
                }
            }
        }
    }
}

impl TypeVisitor for Patterns {
    type Output = ();
    fn visit<M: Model>(self) {
        Self::check::<M>(|_, rng| sampling::any_input::<M>(rng))
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(self) {
        Self::check::<M>(sampling::multirotor_speeds)
    }
}

#[test]
fn the_jacobian_patterns_are_the_irs_and_hold_every_nonzero() {
    for name in MODELS {
        visit_model_type(name, Patterns).expect("a model of MODELS");
    }
}
