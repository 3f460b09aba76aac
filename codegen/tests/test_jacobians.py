"""The exported Jacobians against derivatives of the numpy reference model:
central finite differences (loose, round-off limited) and complex steps
(exact to round-off, so the tolerance is tight)."""

import numpy as np
import pytest

import reference
from conftest import casadi_function, evaluate, param_vector, random_airframe, random_state

RIGID_BODY_ORDER = ("m", "g", "Jx", "Jy", "Jz", "Jxz")


def check_against_fd(A, B, f_x, f_u, x, u):
    A_fd = reference.central_difference(f_x, x, 1e-6 * np.maximum(1.0, np.abs(x)))
    B_fd = reference.central_difference(f_u, u, 1e-6 * np.maximum(1.0, np.abs(u)))
    np.testing.assert_allclose(A, A_fd, rtol=1e-6, atol=1e-6 * max(1.0, np.max(np.abs(A_fd))))
    np.testing.assert_allclose(B, B_fd, rtol=1e-6, atol=1e-6 * max(1.0, np.max(np.abs(B_fd))))
    A_cs = reference.complex_step(f_x, x)
    B_cs = reference.complex_step(f_u, u)
    scale = max(np.max(np.abs(A_cs)), np.max(np.abs(B_cs)))
    np.testing.assert_allclose(A, A_cs, rtol=1e-10, atol=1e-13 * scale)
    np.testing.assert_allclose(B, B_cs, rtol=1e-10, atol=1e-13 * scale)


def test_quadrotor_jacobians_match_finite_differences(rng):
    jac = casadi_function("quadrotor", "jacobians")
    for _ in range(20):
        a = random_airframe(rng)
        assert a["Jxz"] != 0 and a["CT1"] != 0 and a["CT2"] != 0 and a["CQ1"] != 0 and a["CQ2"] != 0
        x = random_state(rng)
        n = rng.uniform(20.0, 120.0, 4)
        A, B = evaluate(jac, x, n, param_vector(a))
        check_against_fd(
            A, B,
            lambda z: reference.quadrotor_xdot(z, n, a),
            lambda z: reference.quadrotor_xdot(x, z, a),
            x, n,
        )


def test_rigid_body_jacobians_match_finite_differences(rng):
    jac = casadi_function("rigid_body", "jacobians")
    for _ in range(20):
        a = random_airframe(rng)
        x = random_state(rng)
        u = rng.normal(0.0, 5.0, 6)
        A, B = evaluate(jac, x, u, [a[name] for name in RIGID_BODY_ORDER])
        check_against_fd(
            A, B,
            lambda z: reference.rigid_body_xdot(z, u[0:3], u[3:6], a),
            lambda z: reference.rigid_body_xdot(x, z[0:3], z[3:6], a),
            x, u,
        )


def test_jacobians_at_extreme_points():
    """Large rates, very unequal inertia, strong wrench: where finite differences lose digits to round-off."""
    x = np.array([
        67.1, -72.5, -58.0, -1.648, 0.4969, 1.5018, 1.474, -5.906, 9.673, -2.277, 0.2424, 2.810,
    ])
    wrench = np.array([-22.3, 423.7, 528.7, -76.5, 122.5, -11.3])
    body = {"m": 32.4, "g": 8.38, "Jx": 0.00102, "Jy": 0.00587, "Jz": 0.00464, "Jxz": -0.00193}
    A, B = evaluate(casadi_function("rigid_body", "jacobians"), x, wrench, [body[k] for k in RIGID_BODY_ORDER])
    A_cs = reference.complex_step(lambda z: reference.rigid_body_xdot(z, wrench[:3], wrench[3:], body), x)
    B_cs = reference.complex_step(lambda z: reference.rigid_body_xdot(x, z[:3], z[3:], body), wrench)
    np.testing.assert_allclose(A, A_cs, rtol=1e-11, atol=1e-13 * np.max(np.abs(A_cs)))
    np.testing.assert_allclose(B, B_cs, rtol=1e-11, atol=1e-13 * np.max(np.abs(B_cs)))


@pytest.mark.parametrize("model", ["rigid_body", "quadrotor"])
def test_dynamics_and_jacobians_agree_with_the_separate_functions(model, rng):
    both = casadi_function(model, "dynamics_and_jacobians")
    dyn = casadi_function(model, "dynamics")
    jac = casadi_function(model, "jacobians")
    n_u = 6 if model == "rigid_body" else 4
    for _ in range(10):
        a = random_airframe(rng)
        p = [a[k] for k in RIGID_BODY_ORDER] if model == "rigid_body" else param_vector(a)
        x = random_state(rng)
        u = rng.uniform(10.0, 100.0, n_u)
        xdot, A, B = evaluate(both, x, u, p)
        np.testing.assert_allclose(xdot, evaluate(dyn, x, u, p)[0], rtol=1e-13, atol=1e-13)
        A2, B2 = evaluate(jac, x, u, p)
        np.testing.assert_allclose(A, A2, rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(B, B2, rtol=1e-13, atol=1e-13)


def test_rigid_body_structural_sparsity():
    """Structural zeros that docs/model.md implies stay out of the pattern (no psi, position dependence)."""
    jac = casadi_function("rigid_body", "jacobians")
    A = jac.sparsity_out(0)
    B = jac.sparsity_out(1)
    pattern_A = np.zeros((12, 12), bool)
    for col in range(12):
        for k in range(A.colind()[col], A.colind()[col + 1]):
            pattern_A[A.row()[k], col] = True
    assert not pattern_A[:, 0:3].any()          # nothing depends on position
    assert not pattern_A[3:12, 5].any()         # only the NED velocity depends on psi
    assert not pattern_A[9:12, 0:9].any()       # rates depend on rates only
    assert B.nnz() == 3 + 5                     # I/m on the force, J^-1 (5 non-zeros) on the moment
