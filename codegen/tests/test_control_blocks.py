"""The blocks control needs: the body velocity from NED with its derivatives by
roll and pitch, and the static allocation matrix, against hand formulas."""

import numpy as np
import pytest

import forces
import reference
from conftest import DEFAULT_AIRFRAME, casadi_function, evaluate, param_vector, random_airframe


def test_velocity_body_is_the_rotated_ned_velocity(rng):
    f = casadi_function("blocks", "velocity_body")
    for _ in range(20):
        phi, theta, psi = euler = rng.uniform(-3.0, 3.0, 3)
        V_E = rng.normal(0.0, 5.0, 3)
        V_b, dV_b = evaluate(f, euler, V_E)
        R = reference.rotation_earth_to_body(phi, theta, psi)
        np.testing.assert_allclose(V_b.ravel(), R @ V_E, rtol=0, atol=1e-13)
        # complex step over (phi, theta) of the seed's expanded R_E^b
        expected = reference.complex_step(
            lambda tilt: reference.rotation_earth_to_body(tilt[0], tilt[1], psi) @ V_E, [phi, theta]
        )
        assert dV_b.shape == (3, 2)
        np.testing.assert_allclose(dV_b, expected, rtol=0, atol=1e-13)


def test_velocity_body_derivatives_by_hand():
    """Level, heading 0, flying north at V: rolling leaves `u` and tilts nothing
    into `v`, `w` (first order: `dV^b/dphi = 0`); pitching up by `theta` moves
    `V` into `w`: `V^b = V*[cos(theta), 0, sin(theta)]`, so `dV^b/dtheta = [0, 0, V]`."""
    V = 3.0
    V_b, dV_b = evaluate(casadi_function("blocks", "velocity_body"), [0.0, 0.0, 0.0], [V, 0.0, 0.0])
    np.testing.assert_allclose(V_b.ravel(), [V, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(dV_b, [[0.0, 0.0], [0.0, 0.0], [0.0, V]], atol=1e-15)
    # descending at w, any heading: rolling right dips y_b towards down (`v = w*sin(phi)`),
    # pitching up lifts x_b away from it (`u = -w*sin(theta)`)
    w = 2.0
    _V_b, dV_b = evaluate(casadi_function("blocks", "velocity_body"), [0.0, 0.0, 0.7], [0.0, 0.0, w])
    np.testing.assert_allclose(dV_b, [[0.0, -w], [w, 0.0], [0.0, 0.0]], atol=1e-15)


def allocation_by_hand(a):
    """docs/model.md at `V_a = 0`: `T_i = k n_i^2`, `Q_i = kq n_i^2`; rows T, L, M, N."""
    k = a["rho"] * a["D"] ** 4 * a["CT0"]
    kq = a["rho"] * a["D"] ** 5 * a["CQ0"]
    half = a["l"] / 2
    x, y = reference.ROTOR_POSITIONS.T
    return np.vstack([np.full(4, k), -half * y * k, half * x * k, -reference.SPIN * kq])


@pytest.mark.parametrize("seed", range(5))
def test_allocation_matrix_is_the_static_rotor_model(seed):
    rng = np.random.default_rng(seed)
    a = DEFAULT_AIRFRAME if seed == 0 else random_airframe(rng)
    (G,) = evaluate(casadi_function("blocks", "allocation_matrix"), param_vector(a))
    np.testing.assert_allclose(G, allocation_by_hand(a), rtol=1e-14, atol=0)
    # and the wrench of the full rotor model at rest is G n^2, whatever CT1, CT2, ...
    for _ in range(5):
        n = rng.uniform(0.0, 150.0, 4)
        F_T, LMN = evaluate(casadi_function("blocks", "rotor_forces_moments"), n, np.zeros(3), param_vector(a))
        np.testing.assert_allclose(G @ n**2, [-F_T[2, 0], *LMN.ravel()], rtol=1e-12, atol=1e-12)


def test_allocation_matrix_rejects_a_rotor_model_not_quadratic_at_rest(monkeypatch):
    """A thrust with a term linear in `n` at zero inflow has no static allocation matrix."""
    import casadi as ca
    from params import QuadrotorParams

    original = forces.rotor_thrust
    monkeypatch.setattr(forces, "rotor_thrust", lambda n, inflow, P: original(n, inflow, P) + P.CT1 * n)
    P = QuadrotorParams(*ca.vertsplit(ca.SX.sym("p", 17)))
    with pytest.raises(ValueError, match="not linear in the squared"):
        forces.allocation_matrix(P)
