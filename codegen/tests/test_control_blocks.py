"""The blocks control needs: the body velocity from NED with its derivatives by
roll and pitch against the reference and by hand, and the static allocation
matrix against the full rotor model (its closed form is pinned in
`test_spec.py`)."""

import numpy as np
import pytest

import forces
import params
import reference
from agreement import EPS, TERM_ROUNDING, assert_matches_reference, extended, extended_jacobian, ir_function, term_scale
from conftest import casadi_function, evaluate, param_vector, random_airframe, random_rotor_speeds, random_vector


def test_velocity_body_is_the_rotated_ned_velocity(rng):
    def body_velocity(tilt, psi, V_E):
        return reference.rotation_earth_to_body(tilt[0], tilt[1], psi) @ V_E

    for _ in range(20):
        phi, theta, psi = euler = random_vector(params.EULER, rng)
        V_E = random_vector(params.VELOCITY_NED, rng)
        tilt = np.array([phi, theta])
        assert_matches_reference(
            "blocks", "velocity_body", [euler, V_E],
            {
                "V_b": extended(body_velocity, tilt, psi, V_E),
                # complex step over (phi, theta) of the seed's expanded R_E^b
                "dV_b": extended_jacobian(body_velocity, [tilt, psi, V_E], 0),
            },
            reference.rotation_earth_to_body,
        )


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


@pytest.mark.parametrize("seed", range(5))
def test_allocation_matrix_is_the_rotor_model_at_rest(seed):
    """The wrench of the full rotor model at rest is `G n^2`, whatever CT1, CT2, CQ1, CQ2."""
    rng = np.random.default_rng(seed)
    a = dict(params.DEFAULT_AIRFRAME) if seed == 0 else random_airframe(rng)
    p = param_vector(a, params.BLOCK_PARAMETERS)
    (G,) = evaluate(casadi_function("blocks", "allocation_matrix"), p)
    (S_G,) = term_scale(ir_function("blocks", "allocation_matrix"), p)
    at_rest = np.zeros(len(params.VELOCITY_BODY.labels))
    for _ in range(5):
        n = random_rotor_speeds(rng)
        F_T, LMN = evaluate(casadi_function("blocks", "rotor_forces_moments"), n, at_rest, p)
        S_F, S_LMN = term_scale(ir_function("blocks", "rotor_forces_moments"), n, at_rest, p)
        wrench = np.array([-F_T[2, 0], *LMN.ravel()])
        allowed = TERM_ROUNDING * EPS * (np.abs(S_G) @ n**2 + np.array([S_F[2, 0], *S_LMN.ravel()]))
        assert np.all(np.abs(G @ n**2 - wrench) <= allowed), (G @ n**2, wrench, allowed)


def test_allocation_matrix_rejects_a_rotor_model_not_quadratic_at_rest(monkeypatch):
    """A thrust with a term linear in `n` at zero inflow has no static allocation matrix."""
    import casadi as ca
    from params import QuadrotorParams

    original = forces.rotor_thrust
    monkeypatch.setattr(forces, "rotor_thrust", lambda n, inflow, P: original(n, inflow, P) + P.CT1 * n)
    P = QuadrotorParams(*ca.vertsplit(ca.SX.sym("p", len(params.QUADROTOR_PARAMETERS.entries))))
    with pytest.raises(ValueError, match="not linear in the squared"):
        forces.allocation_matrix(params.QUADROTOR_AIRFRAME, P)
