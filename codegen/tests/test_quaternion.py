"""The quaternion model `quadrotor_quat` and its Euler-angle conversions against
the numpy reference (`reference.py`: quaternion products, no matrices written
out) and against the Euler-angle model `quadrotor` at the same physical state."""

import numpy as np
import pytest

import params
import reference
from agreement import (
    EPS, TERM_ROUNDING, assert_functions_agree, assert_matches_reference, extended, ir_function, term_scale,
)
from conftest import (
    QUATERNION_SLICE, casadi_function, evaluate, param_vector, random_airframe, random_quat_state,
    random_rotor_speeds, random_state, random_unit_quaternion, random_vector,
)
from test_jacobians import check_jacobians

EULER_SLICE = slice(params.STATE.labels.index("phi"), params.STATE.labels.index("psi") + 1)


def quaternion_state(x):
    """The 13-state of the Euler state `x`: same position, velocity and rates, the attitude converted."""
    return np.concatenate([x[:EULER_SLICE.start], reference.euler_to_quaternion(*x[EULER_SLICE]), x[EULER_SLICE.stop:]])


def convert(name, value):
    (out,) = evaluate(casadi_function("quadrotor_quat", name), value)
    return out.ravel()


def test_dynamics_matches_reference(rng):
    for _ in range(50):
        a = random_airframe(rng)
        x = random_quat_state(rng)
        n = random_rotor_speeds(rng)
        assert_matches_reference(
            "quadrotor_quat", "dynamics", [x, n, param_vector(a)],
            {"xdot": extended(reference.quadrotor_quat_xdot, x, n, a)}, reference.quadrotor_quat_xdot,
        )


def test_jacobians_match_reference(rng):
    for _ in range(20):
        a = random_airframe(rng)
        x = random_quat_state(rng)
        n = random_rotor_speeds(rng)
        check_jacobians("quadrotor_quat", x, n, param_vector(a), reference.quadrotor_quat_xdot, [a])


def test_dynamics_and_jacobians_agree_with_the_separate_functions(rng):
    whole = slice(None)
    for _ in range(10):
        args = [quaternion_state(random_state(rng)), random_rotor_speeds(rng), param_vector(random_airframe(rng))]
        everything = ("quadrotor_quat", "dynamics_and_jacobians", args)
        assert_functions_agree(everything, ("quadrotor_quat", "dynamics", args), [("xdot", whole, "xdot", whole)],
                               "quadrotor_quat: dynamics_and_jacobians disagrees with dynamics")
        assert_functions_agree(everything, ("quadrotor_quat", "jacobians", args),
                               [("A", whole, "A", whole), ("B", whole, "B", whole)],
                               "quadrotor_quat: dynamics_and_jacobians disagrees with jacobians")


def test_agrees_with_the_euler_model_at_the_same_state(rng):
    """Same physical state: equal body-frame derivatives and position rate; `q_dot` is `d q(Theta(t))/dt`."""
    for _ in range(50):
        a = random_airframe(rng)
        x = random_state(rng)
        n = random_rotor_speeds(rng)
        p = param_vector(a)
        xq = quaternion_state(x)
        euler_rows = slice(EULER_SLICE.stop, None)
        quat_rows = slice(QUATERNION_SLICE.stop, None)
        position = slice(0, EULER_SLICE.start)
        assert_functions_agree(
            ("quadrotor_quat", "dynamics", [xq, n, p]), ("quadrotor", "dynamics", [x, n, p]),
            [("xdot", position, "xdot", position), ("xdot", quat_rows, "xdot", euler_rows)],
            "quadrotor_quat and quadrotor disagree at the same physical state",
        )
        # The quaternion's rate along the Euler rates, by a complex step (exact
        # to round-off); its scale carries the Euler rates' through `dq/dTheta`.
        (xdot_euler,) = evaluate(casadi_function("quadrotor", "dynamics"), x, n, p)
        (xdot_quat,) = evaluate(casadi_function("quadrotor_quat", "dynamics"), xq, n, p)
        theta_dot = xdot_euler.ravel()[EULER_SLICE]
        h = 1e-30
        q_dot = np.imag(reference.euler_to_quaternion(*(x[EULER_SLICE] + 1j * h * theta_dot))) / h
        dq = reference.complex_step(lambda e: reference.euler_to_quaternion(*e), x[EULER_SLICE])
        (scale_euler,) = term_scale(ir_function("quadrotor", "dynamics"), x, n, p)
        (scale_quat,) = term_scale(ir_function("quadrotor_quat", "dynamics"), xq, n, p)
        scale = scale_quat.ravel()[QUATERNION_SLICE] + np.abs(dq) @ scale_euler.ravel()[EULER_SLICE]
        difference = np.abs(xdot_quat.ravel()[QUATERNION_SLICE] - q_dot)
        assert np.all(difference <= TERM_ROUNDING * EPS * scale), (difference, scale)


def test_quaternion_norm_is_constant_along_the_kinematics(rng):
    fn = ir_function("quadrotor_quat", "dynamics")
    for _ in range(20):
        args = [quaternion_state(random_state(rng)), random_rotor_speeds(rng), param_vector(random_airframe(rng))]
        (xdot,) = evaluate(casadi_function("quadrotor_quat", "dynamics"), *args)
        (scale,) = term_scale(fn, *args)
        q = args[0][QUATERNION_SLICE]
        assert abs(np.dot(q, xdot.ravel()[QUATERNION_SLICE])) <= TERM_ROUNDING * EPS * np.dot(
            np.abs(q), scale.ravel()[QUATERNION_SLICE]
        )


def test_euler_to_quaternion_matches_reference_and_rotates_alike(rng):
    for _ in range(50):
        euler = random_vector(params.EULER, rng)
        q = assert_matches_reference(
            "quadrotor_quat", "euler_to_quaternion", [euler],
            {"quaternion": extended(reference.euler_to_quaternion, *euler)}, reference.euler_to_quaternion,
        )["quaternion"].ravel()
        assert abs(np.linalg.norm(q) - 1.0) < 1e-15
        # The terms of `R_b^E(q)` (docs/model.md: 1 and twice products of two
        # components) sum to at most `1 + 2|q|^2` per entry, the scale of the
        # rounding of the derivation's `q` that the reference rotates by.
        assert_matches_reference(
            "blocks", "rotation_earth_to_body", [euler],
            {"R": extended(lambda q: reference.rotation_body_to_earth_quat(q).T, q)},
            reference.rotation_body_to_earth_quat, expected_scale={"R": np.full((3, 3), 1 + 2 * np.dot(q, q))},
        )


def test_quaternion_to_euler_matches_reference_and_round_trips(rng):
    for _ in range(200):
        q = random_unit_quaternion(rng)
        euler = assert_matches_reference(
            "quadrotor_quat", "quaternion_to_euler", [q],
            {"euler": extended(reference.quaternion_to_euler, q)}, reference.quaternion_to_euler,
        )["euler"].ravel()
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
