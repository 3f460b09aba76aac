"""docs/model.md "Seed errata": the derivation must not reproduce the seed's errors."""

import math

import numpy as np

from conftest import DEFAULT_AIRFRAME, casadi_function, evaluate, param_vector, random_airframe

SPIN = np.array([+1.0, -1.0, +1.0, -1.0])


def inertia(a):
    return np.array([[a["Jx"], 0, -a["Jxz"]], [0, a["Jy"], 0], [-a["Jxz"], 0, a["Jz"]]])


def test_1_rotor_momentum_is_a_vector_along_z(rng):
    a = random_airframe(rng)
    n = np.array([50.0, 60.0, 70.0, 40.0])
    (H_total,) = evaluate(casadi_function("blocks", "angular_momentum"), np.zeros(3), n, param_vector(a))
    expected_z = a["Jp"] * 2 * math.pi * (50.0 - 60.0 + 70.0 - 40.0)
    np.testing.assert_allclose(H_total.ravel(), [0.0, 0.0, expected_z], rtol=1e-14, atol=0)


def test_2_moments_are_scaled_by_the_inverse_inertia():
    Jx, Jy, Jz, Jxz = 0.02, 0.03, 0.05, 0.004
    L, M, N = 0.3, -0.2, 0.1
    G = Jx * Jz - Jxz**2
    (xdot,) = evaluate(
        casadi_function("rigid_body", "dynamics"),
        np.zeros(12), [0, 0, 0, L, M, N], [1.0, 9.81, Jx, Jy, Jz, Jxz],
    )
    np.testing.assert_allclose(
        xdot.ravel()[9:12], [(Jz * L + Jxz * N) / G, M / Jy, (Jxz * L + Jx * N) / G], rtol=1e-14
    )


def test_2_rotational_dynamics_by_hand_with_rates(rng):
    """`p_dot = (Jz*L + Jxz*N)/G + ...` written out with the gyroscopic coupling of a rigid body."""
    Jx, Jy, Jz, Jxz = 0.02, 0.03, 0.05, 0.004
    L, M, N = 0.3, -0.2, 0.1
    p, q, r = 1.5, -0.7, 0.4
    G = Jx * Jz - Jxz**2
    # Classic aircraft form (Stevens & Lewis), independent of omega x (J omega).
    p_dot = (Jz * L + Jxz * N + Jxz * (Jx - Jy + Jz) * p * q - (Jz**2 - Jz * Jy + Jxz**2) * q * r) / G
    q_dot = (M + (Jz - Jx) * p * r - Jxz * (p**2 - r**2)) / Jy
    r_dot = (Jxz * L + Jx * N + ((Jx - Jy) * Jx + Jxz**2) * p * q - Jxz * (Jx - Jy + Jz) * q * r) / G
    x = np.zeros(12)
    x[9:12] = [p, q, r]
    (xdot,) = evaluate(casadi_function("rigid_body", "dynamics"), x, [0, 0, 0, L, M, N], [1.0, 9.81, Jx, Jy, Jz, Jxz])
    np.testing.assert_allclose(xdot.ravel()[9:12], [p_dot, q_dot, r_dot], rtol=1e-12)


def test_5_position_rate_east_uses_sin_psi():
    """Errata 5: `p_e_dot` contains `u*cos(theta)*sin(psi)`, not `u*cos(theta)*sin(phi)`."""
    phi, theta, psi, u = 0.3, 0.5, 1.1, 2.0
    x = np.zeros(12)
    x[3:7] = [phi, theta, psi, u]
    (xdot,) = evaluate(casadi_function("rigid_body", "dynamics"), x, np.zeros(6), [1.0, 0.0, 1.0, 1.0, 1.0, 0.0])
    np.testing.assert_allclose(
        xdot.ravel()[0:3],
        [u * math.cos(theta) * math.cos(psi), u * math.cos(theta) * math.sin(psi), -u * math.sin(theta)],
        rtol=1e-14,
    )


def test_6_gravity_drag_and_rotor_momentum_are_in_the_equations():
    a = dict(DEFAULT_AIRFRAME, Jxz=0.001)
    f = casadi_function("quadrotor", "dynamics")
    x = np.zeros(12)
    x[6:9] = [2.0, -1.0, 0.5]
    n = np.array([60.0, 70.0, 60.0, 70.0])
    (xdot,) = evaluate(f, x, n, param_vector(a))
    k = a["rho"] * a["CT0"] * a["D"] ** 4
    drag = -k * np.sum(n**2) * a["Kc"] * x[6:9]
    thrust = a["rho"] * a["D"] ** 4 * (a["CT0"] * n**2).sum()
    expected = drag / a["m"] + np.array([0.0, 0.0, a["g"] - thrust / a["m"]])
    np.testing.assert_allclose(xdot.ravel()[6:9], expected, rtol=1e-12)

    # Rotor momentum: with rates, omega_dot changes by -J^-1 (omega x h_r).
    x[9:12] = [0.8, -0.5, 0.3]
    (with_jp,) = evaluate(f, x, n, param_vector(a))
    (without_jp,) = evaluate(f, x, n, param_vector(dict(a, Jp=0.0)))
    h_r = np.array([0.0, 0.0, a["Jp"] * 2 * math.pi * np.dot(SPIN, n)])
    gyro = -np.linalg.solve(inertia(a), np.cross(x[9:12], h_r))
    assert np.linalg.norm(gyro) > 1e-3
    np.testing.assert_allclose(with_jp.ravel()[9:12] - without_jp.ravel()[9:12], gyro, rtol=1e-9, atol=1e-14)


def test_6_omega_dot_depends_on_rotor_speeds_through_rotor_momentum():
    """d(omega_dot)/dn_i gains `-J^-1 (omega x [0, 0, Jp*2*pi*s_i])` when omega != 0 and Jp != 0."""
    a = dict(DEFAULT_AIRFRAME, Jxz=0.002)
    jac = casadi_function("quadrotor", "jacobians")
    x = np.zeros(12)
    x[9:12] = [1.0, -2.0, 0.5]
    n = np.full(4, 70.0)
    _A, B = evaluate(jac, x, n, param_vector(a))
    _A0, B0 = evaluate(jac, x, n, param_vector(dict(a, Jp=0.0)))
    for i in range(4):
        dh = np.array([0.0, 0.0, a["Jp"] * 2 * math.pi * SPIN[i]])
        expected = -np.linalg.solve(inertia(a), np.cross(x[9:12], dh))
        np.testing.assert_allclose(B[9:12, i] - B0[9:12, i], expected, rtol=1e-9, atol=1e-15)
        assert abs(expected[0]) > 1e-3


def test_8_gimbal_lock():
    """`det H = cos(theta)`; at `theta = +-pi/2`, only `phi_dot -+ psi_dot = p` is defined."""
    f = casadi_function("blocks", "euler_rate_matrix")
    for phi, theta in [(0.3, 0.2), (-1.0, 1.1), (2.0, -0.7)]:
        (H,) = evaluate(f, [phi, theta, 0.4])
        assert abs(np.linalg.det(H) - math.cos(theta)) < 1e-14
    p = 5.0
    for theta, sign in [(math.pi / 2, -1.0), (-math.pi / 2, +1.0)]:
        (H,) = evaluate(f, [0.7, theta, 0.0])
        for phi_dot in [0.0, 1.0, 10.0]:
            psi_dot = (phi_dot - p) / -sign  # phi_dot + sign*psi_dot = p
            omega = H @ [phi_dot, 0.0, psi_dot]
            np.testing.assert_allclose(omega, [p, 0.0, 0.0], atol=1e-12)


def test_9_state_order_is_position_angles_velocity_rates():
    x = np.zeros(12)
    x[6] = 1.0   # u: moves north
    x[9] = 0.5   # p: rolls
    (xdot,) = evaluate(casadi_function("rigid_body", "dynamics"), x, np.zeros(6), [1.0, 0.0, 1.0, 1.0, 1.0, 0.0])
    np.testing.assert_allclose(xdot.ravel(), [1.0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0, 0], atol=1e-15)
