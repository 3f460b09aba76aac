"""Forces and moments: seed sections "Model Gravity" (eq. 15) and "Aerodynamic
Forces and Moments" (eq. 18, 19 and the propeller model), docs/model.md
"Rotors: layout, thrust, torque, wrench" and "Multirotors from a rotor table".

The rotor functions take the airframe's rotor table (an `airframe.Airframe`,
read from `codegen/airframes/NAME.toml`) and sum over its rotors, for any
number of rotors. Parameters come as a named view of the airframe's
parameter vector (`params.params_view`) of SX scalars; rotor speeds `n_i`
are in rev/s. All functions take and return CasADi SX expressions.

The rotor table's axes and turning directions are numbers, so a zero
coefficient leaves its term out of the expression (the Jacobians keep the
sparsity of the layout), a coefficient of +-1 multiplies nothing, and terms
with one common coefficient are summed before it multiplies
(`linear_combination`).
"""

from functools import reduce
from operator import add

import casadi as ca

from frames import rotation_earth_to_body, rotation_earth_to_body_quaternion


def _is_number(value):
    return isinstance(value, (int, float))


def _times(coefficient, term):
    if coefficient == 1:
        return term
    if coefficient == -1:
        return -term
    return coefficient * term


def linear_combination(coefficients, terms):
    """`sum(c_i * t_i)`, None when every coefficient is the number 0.

    Number coefficients equal to 0 drop their term; when the remaining
    coefficients are all one number `c`, the result is `c * (t_1 + t_2 + ...)`.
    Coefficients may be SX expressions (the rotor positions).
    """
    pairs = [(c, t) for c, t in zip(coefficients, terms) if not (_is_number(c) and c == 0)]
    if not pairs:
        return None
    first = pairs[0][0]
    if all(_is_number(c) and c == first for c, _t in pairs):
        return _times(first, reduce(add, (t for _c, t in pairs)))
    return reduce(add, (_times(c, t) if _is_number(c) else c * t for c, t in pairs))


def _sum_parts(*parts):
    """The sum of the parts that are not None; 0 when all are."""
    present = [p for p in parts if p is not None]
    return reduce(add, present) if present else 0


def cross_constant(r, a):
    """`r x a` for a vector `r` (numbers or SX) and a constant vector `a` of numbers; None for a zero component."""
    return (
        linear_combination([a[2], -a[1]], [r[1], r[2]]),
        linear_combination([a[0], -a[2]], [r[2], r[0]]),
        linear_combination([a[1], -a[0]], [r[0], r[1]]),
    )


def gravity_body(euler, m, g):
    """Gravity in body axes `F_g^b = R_E^b * F_g^E` with `F_g^E = [0, 0, m*g]` (seed eq. 15).

    `F_g^b = m*g*[-sin(theta), cos(theta)*sin(phi), cos(theta)*cos(phi)]`: NED
    points down, so gravity is `+m*g` along `z_E` (docs/model.md errata 3: the seed
    flips all three signs). Independent of the yaw `psi`.
    """
    return ca.mtimes(rotation_earth_to_body(euler), gravity_earth(m, g))


def gravity_earth(m, g):
    """Gravity in NED earth axes `F_g^E = [0, 0, m*g]` (N): down is `+z_E` (docs/model.md errata 3)."""
    return ca.vertcat(0, 0, m * g)


def gravity_body_quaternion(quat, m, g):
    """Gravity in body axes `F_g^b = R_E^b(q) * F_g^E` of the quaternion model (docs/model.md "Quaternion variant").

    `F_g^b = m*g*[2*(q_x*q_z - q_w*q_y), 2*(q_y*q_z + q_w*q_x), 1 - 2*(q_x^2 + q_y^2)]`,
    the bottom row of `R_b^E(q)` times `m*g`.
    """
    return ca.mtimes(rotation_earth_to_body_quaternion(quat), gravity_earth(m, g))


def inflow_speed(velocity_body, axis):
    """Axial inflow `V_a = axis . V^b` of a rotor: the airspeed along its thrust axis (m/s).

    For the upward axis `[0, 0, -1]` of the shipped airframes, `V_a = -w`,
    positive when climbing.
    """
    return linear_combination(axis, ca.vertsplit(velocity_body))


def rotor_thrust(n, inflow, P):
    """Propeller thrust `T = rho*n^2*D^4*C_T(J)`, `J = V_a/(n*D)`, multiplied out.

    `T = rho*D^4*(CT0*n^2 + CT1*n*V_a/D + CT2*(V_a/D)^2)`, smooth at `n = 0`.
    """
    a = inflow / P.D
    return P.rho * P.D**4 * (P.CT0 * n**2 + P.CT1 * n * a + P.CT2 * a**2)


def rotor_torque(n, inflow, P):
    """Propeller torque `Q = rho*n^2*D^5*C_Q(J)`, `J = V_a/(n*D)`, multiplied out.

    `Q = rho*D^5*(CQ0*n^2 + CQ1*n*V_a/D + CQ2*(V_a/D)^2)`, smooth at `n = 0`.
    """
    a = inflow / P.D
    return P.rho * P.D**5 * (P.CQ0 * n**2 + P.CQ1 * n * a + P.CQ2 * a**2)


def rotor_thrust_torque(airframe, rotor_speeds, velocity_body, P):
    """Thrust `T_i` (N) and torque `Q_i` (N m) of every rotor of `airframe` (seed propeller model).

    `T_i = rho*D^4*(CT0*n_i^2 + CT1*n_i*V_a,i/D + CT2*(V_a,i/D)^2)`,
    `Q_i = rho*D^5*(CQ0*n_i^2 + CQ1*n_i*V_a,i/D + CQ2*(V_a,i/D)^2)`, the
    polynomials `C_T(J)`, `C_Q(J)` in the advance ratio `J = V_a/(n*D)`
    multiplied out, with the axial inflow `V_a,i = a_i . V^b` along rotor i's
    thrust axis `a_i`. One entry per rotor; every rotor has the same propeller.
    """
    inflows = {}
    for rotor in airframe.rotors:
        if rotor.axis not in inflows:
            inflows[rotor.axis] = inflow_speed(velocity_body, rotor.axis)
    speeds = ca.vertsplit(rotor_speeds)
    pairs = [(n, inflows[rotor.axis]) for n, rotor in zip(speeds, airframe.rotors)]
    thrust = ca.vertcat(*[rotor_thrust(n, inflow, P) for n, inflow in pairs])
    torque = ca.vertcat(*[rotor_torque(n, inflow, P) for n, inflow in pairs])
    return thrust, torque


def rotor_positions(airframe, P):
    """Rotor positions `r_i` (m, body axes) as `(scale, rows)`: `r_i = scale * rows[i]`.

    With positions in metres, `scale` is None and each row is the rotor's
    parameters `(x_i, y_i, z_i)`; with a position unit such as `l/2`, `scale`
    is that unit (`P.l / 2`) and the rows are the file's numbers.
    """
    if airframe.scale is None:
        return None, [tuple(getattr(P, f"{c}{rotor.number}") for c in "xyz") for rotor in airframe.rotors]
    unit = getattr(P, airframe.scale.parameter)
    if airframe.scale.divisor != 1:
        unit = unit / airframe.scale.divisor
    return unit, [rotor.position for rotor in airframe.rotors]


def rotor_forces_moments(airframe, rotor_speeds, velocity_body, P):
    """Rotor force `F_T` (N) and moment `[L, M, N]` (N m) on the airframe, body axes: sums over the rotor table.

    Rotor i at `r_i` pushes with `F_i = T_i * a_i` along its unit thrust axis
    `a_i`, and its motor holds it against its drag torque with
    `-k_i * Q_i * a_i` on the airframe, `k_i = +1` for a rotor turning
    counter-clockwise seen from where the thrust points (PX4's positive KM),
    `-1` for clockwise:
    `F_T = sum(T_i * a_i)`, `[L, M, N] = sum(r_i x (T_i * a_i) - k_i * Q_i * a_i)`.
    """
    thrust, torque = rotor_thrust_torque(airframe, rotor_speeds, velocity_body, P)
    T = ca.vertsplit(thrust)
    Q = ca.vertsplit(torque)
    rotors = airframe.rotors
    force = [linear_combination([r.axis[j] for r in rotors], T) for j in range(3)]
    scale, rows = rotor_positions(airframe, P)
    arms = [cross_constant(row, rotor.axis) for row, rotor in zip(rows, rotors)]
    arm = [linear_combination([a[j] if a[j] is not None else 0 for a in arms], T) for j in range(3)]
    if scale is not None:
        arm = [None if a is None else scale * a for a in arm]
    reaction = [linear_combination([-r.turning * r.axis[j] for r in rotors], Q) for j in range(3)]
    moments = [_sum_parts(arm[j], reaction[j]) for j in range(3)]
    return ca.vertcat(*[_sum_parts(f) for f in force]), ca.vertcat(*moments)


def drag_force(velocity_body, rotor_speeds, P):
    """Lumped drag `F_A^b` (N), body axes (seed eq. 18, aerodynamic moments `M_A^b = 0`, eq. 19).

    `F_A = -rho*CT0*D^4*(n_1^2 + ... + n_N^2)*Kc*V^b`, summed over every rotor, the
    seed's `C_T` read as the static coefficient `CT0`.
    """
    n_squared = sum(n**2 for n in ca.vertsplit(rotor_speeds))
    return -P.rho * P.CT0 * P.D**4 * n_squared * P.Kc * velocity_body


def wrench_allocation_matrix(airframe, P):
    """Static allocation matrix `G`: `[X, Y, Z, L, M, N] = G * [n_1^2, ..., n_N^2]` at zero inflow (docs/model.md "Static allocation and PX4's effectiveness matrix").

    `[X, Y, Z]` is the rotor force `F_T` and `[L, M, N]` the rotor moment of
    `rotor_forces_moments`, body axes FRD. At rest (`V^b = 0`, so `V_a = 0`)
    the rotor model is `T_i = k*n_i^2`, `Q_i = kq*n_i^2` with
    `k = rho*D^4*CT0`, `kq = rho*D^5*CQ0`; the wrench is linear in the squared
    speeds and `G` is its Jacobian with respect to them: column i is
    `[k*a_i ; k*(r_i x a_i) - k_i*kq*a_i]`, PX4's effectiveness of rotor i
    (`ActuatorEffectivenessRotors::computeEffectivenessMatrix`, rows
    `[Mx, My, Mz, Fx, Fy, Fz]`) with its two halves swapped and `CT = k`,
    `KM = k_i*kq/k`. Any unit thrust axis: a table with vertical axes has
    zero rows `X` and `Y`.
    """
    squared_speeds = ca.SX.sym("n_squared", airframe.rotor_count)
    force, moments = rotor_forces_moments(airframe, ca.sqrt(squared_speeds), ca.SX.zeros(3, 1), P)
    G = ca.jacobian(ca.vertcat(force, moments), squared_speeds)
    if ca.depends_on(G, squared_speeds):
        raise ValueError(
            "allocation_matrix: the rotor wrench at zero inflow is not linear in the squared"
            " rotor speeds, so no static allocation matrix exists for this rotor model"
        )
    return G


def allocation_matrix(airframe, P):
    """Static allocation matrix `G`: `[T, L, M, N] = G * [n_1^2, ..., n_N^2]` at zero inflow (docs/model.md "Static allocation").

    The rows of `wrench_allocation_matrix` that a quadrotor's mixer inverts:
    `T = -Z` the total thrust along `-z_b`, then the moments. It exists for
    thrust axes along `z_b`, where `F_T` has no `x` or `y` component.
    """
    G = wrench_allocation_matrix(airframe, P)
    if G[0:2, :].nnz() > 0:
        raise ValueError(
            f"allocation_matrix: airframe '{airframe.name}' ({airframe.path}) has a thrust axis off `z_b`, so"
            " the rotor force has x or y components that the rows [T, L, M, N] leave out"
        )
    return ca.vertcat(-G[2, :], G[3:6, :])
