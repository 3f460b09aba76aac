"""The quaternion model `quadrotor_quat` and its Euler-angle conversions against
the numpy reference (`reference.py`: quaternion products, no matrices written
out) and against the Euler-angle model `quadrotor` at the same physical state."""

import numpy as np
import pytest

import reference
from conftest import DEFAULT_AIRFRAME, casadi_function, evaluate, param_vector, random_airframe, random_state
from test_jacobians import check_against_fd


def quaternion_state(x):
    """The 13-state of the Euler state `x`: same position, velocity and rates, the attitude converted."""
    return np.concatenate([x[0:3], reference.euler_to_quaternion(*x[3:6]), x[6:12]])


def random_quaternion(rng):
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def convert(name, value):
    (out,) = evaluate(casadi_function("quadrotor_quat", name), value)
    return out.ravel()


def test_dynamics_matches_reference(rng):
    f = casadi_function("quadrotor_quat", "dynamics")
    for _ in range(50):
        a = random_airframe(rng)
        x = random_state(rng)
        x = np.concatenate([x[0:3], random_quaternion(rng), x[6:12]])
        n = rng.uniform(10.0, 150.0, 4)
        (xdot,) = evaluate(f, x, n, param_vector(a))
        np.testing.assert_allclose(xdot.ravel(), reference.quadrotor_quat_xdot(x, n, a), rtol=1e-10, atol=1e-10)


def test_jacobians_match_finite_differences(rng):
    jac = casadi_function("quadrotor_quat", "jacobians")
    for _ in range(20):
        a = random_airframe(rng)
        x = random_state(rng)
        x = np.concatenate([x[0:3], random_quaternion(rng), x[6:12]])
        n = rng.uniform(20.0, 120.0, 4)
        A, B = evaluate(jac, x, n, param_vector(a))
        assert A.shape == (13, 13) and B.shape == (13, 4)
        check_against_fd(
            A, B,
            lambda z: reference.quadrotor_quat_xdot(z, n, a),
            lambda z: reference.quadrotor_quat_xdot(x, z, a),
            x, n,
        )


def test_dynamics_and_jacobians_agree_with_the_separate_functions(rng):
    both = casadi_function("quadrotor_quat", "dynamics_and_jacobians")
    for _ in range(10):
        p = param_vector(random_airframe(rng))
        x = quaternion_state(random_state(rng))
        u = rng.uniform(10.0, 100.0, 4)
        xdot, A, B = evaluate(both, x, u, p)
        np.testing.assert_allclose(xdot, evaluate(casadi_function("quadrotor_quat", "dynamics"), x, u, p)[0],
                                   rtol=1e-13, atol=1e-13)
        A2, B2 = evaluate(casadi_function("quadrotor_quat", "jacobians"), x, u, p)
        np.testing.assert_allclose(A, A2, rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(B, B2, rtol=1e-13, atol=1e-13)


def test_agrees_with_the_euler_model_at_the_same_state(rng):
    """Same physical state: equal body-frame derivatives and position rate; `q_dot` is `d q(Theta(t))/dt`."""
    quat = casadi_function("quadrotor_quat", "dynamics")
    euler = casadi_function("quadrotor", "dynamics")
    for _ in range(50):
        a = random_airframe(rng)
        x = random_state(rng)
        n = rng.uniform(10.0, 150.0, 4)
        (xdot_euler,) = evaluate(euler, x, n, param_vector(a))
        (xdot_quat,) = evaluate(quat, quaternion_state(x), n, param_vector(a))
        xdot_euler, xdot_quat = xdot_euler.ravel(), xdot_quat.ravel()
        np.testing.assert_allclose(xdot_quat[0:3], xdot_euler[0:3], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(xdot_quat[7:13], xdot_euler[6:12], rtol=1e-12, atol=1e-12)
        # the quaternion's rate along the Euler rates, by a complex step (exact to round-off)
        theta_dot = xdot_euler[3:6]
        h = 1e-30
        q_dot = np.imag(reference.euler_to_quaternion(*(x[3:6] + 1j * h * theta_dot))) / h
        np.testing.assert_allclose(xdot_quat[3:7], q_dot, rtol=1e-11, atol=1e-12 * np.max(np.abs(theta_dot)))


def test_quaternion_norm_is_constant_along_the_kinematics(rng):
    f = casadi_function("quadrotor_quat", "dynamics")
    for _ in range(20):
        x = quaternion_state(random_state(rng))
        (xdot,) = evaluate(f, x, rng.uniform(10.0, 150.0, 4), param_vector(random_airframe(rng)))
        assert abs(np.dot(x[3:7], xdot.ravel()[3:7])) < 1e-14 * np.max(np.abs(x[10:13]))


def test_hover_closed_form():
    """The jacobians doc's hover entries, from docs/model.md's formulas (default airframe, CT1 != 0)."""
    a = dict(DEFAULT_AIRFRAME, CT1=-0.04, Jxz=0.002)
    k = a["rho"] * a["D"] ** 4 * a["CT0"]
    n_h = np.sqrt(a["m"] * a["g"] / (4 * k))
    x = np.zeros(13)
    x[3] = 1.0
    u = np.full(4, n_h)
    xdot, A, B = evaluate(casadi_function("quadrotor_quat", "dynamics_and_jacobians"), x, u, param_vector(a))
    np.testing.assert_allclose(xdot.ravel(), 0.0, atol=1e-12)
    g, m = a["g"], a["m"]
    A_expected = np.zeros((13, 13))
    A_expected[0:3, 7:10] = np.eye(3)
    A_expected[4:7, 10:13] = 0.5 * np.eye(3)
    A_expected[7, 5] = -2 * g
    A_expected[8, 4] = 2 * g
    A_expected[7:10, 7:10] = -g * a["Kc"] * np.eye(3)
    A_expected[9, 9] += 4 * a["rho"] * a["D"] ** 3 * a["CT1"] * n_h / m
    np.testing.assert_allclose(A, A_expected, atol=1e-12)
    B_expected = np.zeros((13, 4))
    B_expected[9, :] = -2 * k * n_h / m
    J = reference.inertia(a["Jx"], a["Jy"], a["Jz"], a["Jxz"])
    kq = a["rho"] * a["D"] ** 5 * a["CQ0"]
    for i in range(4):
        x_i, y_i = a["l"] / 2 * reference.ROTOR_POSITIONS[i]
        dLMN = 2 * n_h * np.array([-y_i * k, x_i * k, -reference.SPIN[i] * kq])
        B_expected[10:13, i] = np.linalg.solve(J, dLMN)
    np.testing.assert_allclose(B, B_expected, rtol=1e-12, atol=1e-12)


def test_euler_to_quaternion_matches_reference_and_rotates_alike(rng):
    for _ in range(50):
        euler = rng.uniform(-3.2, 3.2, 3)
        q = convert("euler_to_quaternion", euler)
        np.testing.assert_allclose(q, reference.euler_to_quaternion(*euler), atol=1e-15)
        assert abs(np.linalg.norm(q) - 1.0) < 1e-15
        (R_eb,) = evaluate(casadi_function("blocks", "rotation_earth_to_body"), euler)
        np.testing.assert_allclose(reference.rotation_body_to_earth_quat(q), R_eb.T, atol=1e-15)


def test_quaternion_to_euler_matches_reference_and_round_trips(rng):
    for _ in range(200):
        q = random_quaternion(rng)
        euler = convert("quaternion_to_euler", q)
        np.testing.assert_allclose(euler, reference.quaternion_to_euler(q), atol=1e-12)
        assert abs(euler[1]) <= np.pi / 2 and np.all(np.abs(euler) <= np.pi)
        back = convert("euler_to_quaternion", euler)
        sign = np.sign(np.dot(back, q))
        np.testing.assert_allclose(sign * back, q, atol=1e-15 / max(np.cos(euler[1]), 1e-3) + 1e-15)
        # any positive scale of q gives the same angles
        np.testing.assert_allclose(convert("quaternion_to_euler", 3.7 * q), euler, atol=1e-15)
        np.testing.assert_allclose(convert("quaternion_to_euler", 1e-3 * q), euler, atol=1e-15)
    for _ in range(200):
        euler = rng.uniform(-1.0, 1.0, 3) * np.array([np.pi, np.pi / 2, np.pi])
        np.testing.assert_allclose(convert("quaternion_to_euler", convert("euler_to_quaternion", euler)), euler,
                                   atol=1e-14 / np.cos(euler[1]))


@pytest.mark.parametrize("theta", [np.pi / 2 - 1e-6, -np.pi / 2 + 1e-7, np.pi / 2, -np.pi / 2])
def test_pitch_near_gimbal_lock_is_recovered_to_rounding(theta):
    """`theta` as atan2 of `sin(theta)` and `|cos(theta)|`: `asin` would lose half the digits here."""
    q = reference.euler_to_quaternion(0.3, theta, -0.8)
    got = convert("quaternion_to_euler", q)[1]
    assert abs(got - theta) < 4e-16
