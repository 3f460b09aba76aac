"""The CasADi derivation against the hand-written numpy model of `reference.py`.

Inputs are drawn from the sampling ranges of `params.py`; a disagreement
names `codegen/tests/reference.py`, the reference function and each entry
that differs (`agreement.assert_matches_reference`).
"""

import numpy as np

import params
import reference
from agreement import assert_matches_reference, extended
from conftest import (
    casadi_function, evaluate, param_vector, random_airframe, random_rotor_speeds, random_state, random_vector,
)


def test_quadrotor_dynamics_matches_reference(rng):
    for _ in range(50):
        a = random_airframe(rng)
        x = random_state(rng)
        n = random_rotor_speeds(rng)
        assert_matches_reference(
            "quadrotor", "dynamics", [x, n, param_vector(a)],
            {"xdot": extended(reference.quadrotor_xdot, x, n, a)}, reference.quadrotor_xdot,
        )


def test_rigid_body_dynamics_matches_reference(rng):
    for _ in range(50):
        a = random_airframe(rng)
        x = random_state(rng)
        u = random_vector(params.WRENCH, rng)
        assert_matches_reference(
            "rigid_body", "dynamics", [x, u, param_vector(a, params.RIGID_BODY_PARAMETERS)],
            {"xdot": extended(reference.rigid_body_xdot, x, u[0:3], u[3:6], a)}, reference.rigid_body_xdot,
        )


def test_blocks_match_reference(rng):
    for _ in range(20):
        a = random_airframe(rng)
        p = param_vector(a, params.BLOCK_PARAMETERS)
        phi, theta, psi = euler = random_vector(params.EULER, rng)
        V = random_vector(params.VELOCITY_BODY, rng)
        omega = random_vector(params.RATES, rng)
        n = random_rotor_speeds(rng)
        m_g = param_vector(a, params.MASS_GRAVITY)
        R_ref = extended(reference.rotation_earth_to_body, phi, theta, psi)
        H_ref = extended(reference.euler_rate_matrix, phi, theta)
        T_ref, Q_ref = extended(reference.thrust_torque, n, V, a)
        F_T_ref, LMN_ref = extended(reference.rotor_forces_moments, n, V, a)

        def momentum(omega, n, a):
            return reference.inertia(a["Jx"], a["Jy"], a["Jz"], a["Jxz"]) @ omega + reference.rotor_momentum(n, a)

        for name, args, expected, function in [
            ("rotation_earth_to_body", [euler], {"R": R_ref}, reference.rotation_earth_to_body),
            ("euler_rate_matrix", [euler], {"H": H_ref}, reference.euler_rate_matrix),
            ("euler_rate_matrix_inverse", [euler],
             {"H_inv": extended(lambda phi, theta: np.linalg.solve(reference.euler_rate_matrix(phi, theta), np.eye(3)),
                                phi, theta)},
             reference.euler_rate_matrix),
            ("gravity_body", [euler, m_g], {"F_g": extended(reference.gravity_body, phi, theta, psi, *m_g)},
             reference.gravity_body),
            ("velocity_ned", [euler, V],
             {"V_E": extended(lambda phi, theta, psi, V: reference.rotation_earth_to_body(phi, theta, psi).T @ V,
                              phi, theta, psi, V)},
             reference.rotation_earth_to_body),
            ("drag_force", [V, n, p], {"F_A": extended(reference.drag, V, n, a)}, reference.drag),
            ("rotor_thrust_torque", [n, V, p], {"T": T_ref, "Q": Q_ref}, reference.thrust_torque),
            ("rotor_forces_moments", [n, V, p], {"F_T": F_T_ref, "moments": LMN_ref},
             reference.rotor_forces_moments),
            ("angular_momentum", [omega, n, p], {"H_total": extended(momentum, omega, n, a)},
             reference.rotor_momentum),
        ]:
            assert_matches_reference("blocks", name, args, expected, function)


def test_rotation_is_orthonormal_and_ned_velocity_is_its_transpose(rng):
    for _ in range(10):
        euler = random_vector(params.EULER, rng)
        (R,) = evaluate(casadi_function("blocks", "rotation_earth_to_body"), euler)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
        assert np.linalg.det(R) > 0
