"""The CasADi derivation against the hand-written numpy model of `reference.py`."""

import numpy as np

import reference
from conftest import DEFAULT_AIRFRAME, casadi_function, evaluate, param_vector, random_airframe, random_state

RIGID_BODY_ORDER = ("m", "g", "Jx", "Jy", "Jz", "Jxz")


def test_params_order_is_model_md():
    import params

    assert params.QUADROTOR_PARAM_NAMES == (
        "m", "g", "Jx", "Jy", "Jz", "Jxz", "Jp", "l", "D", "rho",
        "CT0", "CT1", "CT2", "CQ0", "CQ1", "CQ2", "Kc",
    )
    assert params.RIGID_BODY_PARAM_NAMES == RIGID_BODY_ORDER
    assert params.DEFAULT_AIRFRAME == DEFAULT_AIRFRAME


def test_quadrotor_dynamics_matches_reference(rng):
    f = casadi_function("quadrotor", "dynamics")
    for _ in range(50):
        a = random_airframe(rng)
        x = random_state(rng)
        n = rng.uniform(10.0, 150.0, 4)
        (xdot,) = evaluate(f, x, n, param_vector(a))
        np.testing.assert_allclose(xdot.ravel(), reference.quadrotor_xdot(x, n, a), rtol=1e-10, atol=1e-10)


def test_rigid_body_dynamics_matches_reference(rng):
    f = casadi_function("rigid_body", "dynamics")
    for _ in range(50):
        a = random_airframe(rng)
        x = random_state(rng)
        u = rng.normal(0.0, 5.0, 6)
        (xdot,) = evaluate(f, x, u, [a[name] for name in RIGID_BODY_ORDER])
        expected = reference.rigid_body_xdot(x, u[0:3], u[3:6], a)
        np.testing.assert_allclose(xdot.ravel(), expected, rtol=1e-10, atol=1e-10)


def test_blocks_match_reference(rng):
    for _ in range(20):
        a = random_airframe(rng)
        p = param_vector(a)
        phi, theta, psi = euler = rng.uniform(-1.2, 1.2, 3)
        V = rng.normal(0.0, 3.0, 3)
        omega = rng.normal(0.0, 2.0, 3)
        n = rng.uniform(10.0, 150.0, 4)
        R_ref = reference.rotation_earth_to_body(phi, theta, psi)
        H_ref = reference.euler_rate_matrix(phi, theta)

        (R,) = evaluate(casadi_function("blocks", "rotation_earth_to_body"), euler)
        np.testing.assert_allclose(R, R_ref, atol=1e-14)
        (H,) = evaluate(casadi_function("blocks", "euler_rate_matrix"), euler)
        np.testing.assert_allclose(H, H_ref, atol=1e-14)
        (H_inv,) = evaluate(casadi_function("blocks", "euler_rate_matrix_inverse"), euler)
        np.testing.assert_allclose(H_inv, np.linalg.inv(H_ref), rtol=1e-12, atol=1e-12)
        (V_E,) = evaluate(casadi_function("blocks", "velocity_ned"), euler, V)
        np.testing.assert_allclose(V_E.ravel(), R_ref.T @ V, atol=1e-13)
        (F_A,) = evaluate(casadi_function("blocks", "drag_force"), V, n, p)
        np.testing.assert_allclose(F_A.ravel(), reference.drag(V, n, a), rtol=1e-12)
        T, Q = evaluate(casadi_function("blocks", "rotor_thrust_torque"), n, V, p)
        T_ref, Q_ref = reference.thrust_torque(n, V[2], a)
        np.testing.assert_allclose(T.ravel(), T_ref, rtol=1e-12)
        np.testing.assert_allclose(Q.ravel(), Q_ref, rtol=1e-12)
        F_T, LMN = evaluate(casadi_function("blocks", "rotor_forces_moments"), n, V, p)
        F_T_ref, LMN_ref = reference.rotor_forces_moments(n, V[2], a)
        np.testing.assert_allclose(F_T.ravel(), F_T_ref, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(LMN.ravel(), LMN_ref, rtol=1e-11, atol=1e-12)
        (H_total,) = evaluate(casadi_function("blocks", "angular_momentum"), omega, n, p)
        J = reference.inertia(a["Jx"], a["Jy"], a["Jz"], a["Jxz"])
        np.testing.assert_allclose(
            H_total.ravel(), J @ omega + reference.rotor_momentum(n, a), rtol=1e-12, atol=1e-15
        )


def test_rotation_is_orthonormal_and_ned_velocity_is_its_transpose(rng):
    for _ in range(10):
        euler = rng.uniform(-3.0, 3.0, 3)
        (R,) = evaluate(casadi_function("blocks", "rotation_earth_to_body"), euler)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
        assert np.linalg.det(R) > 0


def test_thrust_is_smooth_at_zero_speed():
    """The multiplied-out polynomial is finite at n = 0 (the advance ratio is not)."""
    a = dict(DEFAULT_AIRFRAME, CT1=-0.05, CT2=0.02, CQ1=0.01, CQ2=-0.003)
    T, Q = evaluate(
        casadi_function("blocks", "rotor_thrust_torque"), np.zeros(4), [0.0, 0.0, -2.0], param_vector(a)
    )
    Va_over_D = 2.0 / a["D"]
    np.testing.assert_allclose(T.ravel(), a["rho"] * a["D"] ** 4 * a["CT2"] * Va_over_D**2, rtol=1e-13)
    np.testing.assert_allclose(Q.ravel(), a["rho"] * a["D"] ** 5 * a["CQ2"] * Va_over_D**2, rtol=1e-13)
