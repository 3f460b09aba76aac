"""Forces and moments: seed sections "Model Gravity" (eq. 15) and "Aerodynamic
Forces and Moments" (eq. 18, 19 and the propeller model), docs/model.md "Model
`quadrotor`".

Parameters come as a `params.QuadrotorParams` of SX scalars; rotor speeds `n_i`
are in rev/s. All functions take and return CasADi SX expressions.
"""

import casadi as ca

from frames import rotation_earth_to_body, rotation_earth_to_body_quaternion

# docs/model.md rotor layout: rotor i sits at `(x_i, y_i, 0) = (l/2) * ROTOR_CORNERS[i]`
# (1 front-right, 2 rear-right, 3 rear-left, 4 front-left) and spins about
# `ROTOR_SPIN[i] * z_b` (seed sign pattern `n1 - n2 + n3 - n4`).
ROTOR_CORNERS = ((+1, +1), (-1, +1), (-1, -1), (+1, -1))
ROTOR_SPIN = (+1, -1, +1, -1)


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


def inflow_speed(velocity_body):
    """Axial inflow `V_a = -w` of the rotors: the airspeed along the thrust axis `-z_b`."""
    return -velocity_body[2]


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


def rotor_thrust_torque(rotor_speeds, velocity_body, P):
    """Thrust `T_i` (N) and torque `Q_i` (N m) of the four rotors (seed propeller model).

    `T_i = rho*D^4*(CT0*n_i^2 + CT1*n_i*V_a/D + CT2*(V_a/D)^2)`,
    `Q_i = rho*D^5*(CQ0*n_i^2 + CQ1*n_i*V_a/D + CQ2*(V_a/D)^2)`, with the
    polynomials `C_T(J)`, `C_Q(J)` in the advance ratio `J = V_a/(n*D)`
    multiplied out, and the axial inflow `V_a = -w`. One entry per rotor.
    """
    inflow = inflow_speed(velocity_body)
    speeds = ca.vertsplit(rotor_speeds)
    thrust = ca.vertcat(*[rotor_thrust(n, inflow, P) for n in speeds])
    torque = ca.vertcat(*[rotor_torque(n, inflow, P) for n in speeds])
    return thrust, torque


def rotor_forces_moments(rotor_speeds, velocity_body, P):
    """Rotor force `F_T` (N) and moment `[L, M, N]` (N m) on the airframe, body axes.

    `F_T = [0, 0, -(T1 + T2 + T3 + T4)]`;
    `L = (l/2)*(-T1 - T2 + T3 + T4)` (sum of `-y_i*T_i`),
    `M = (l/2)*(T1 - T2 - T3 + T4)` (sum of `x_i*T_i`),
    `N = -Q1 + Q2 - Q3 + Q4` (reaction torque `-s_i*Q_i`, spin `s = [+1, -1, +1, -1]`).
    Rotors 1..4 sit front-right, rear-right, rear-left, front-left on a square of
    side `l`.
    """
    thrust, torque = rotor_thrust_torque(rotor_speeds, velocity_body, P)
    T = ca.vertsplit(thrust)
    Q = ca.vertsplit(torque)
    half_side = P.l / 2
    force = ca.vertcat(0, 0, -(T[0] + T[1] + T[2] + T[3]))
    roll = half_side * sum(-y * t for (_x, y), t in zip(ROTOR_CORNERS, T))
    pitch = half_side * sum(x * t for (x, _y), t in zip(ROTOR_CORNERS, T))
    yaw = sum(-s * q for s, q in zip(ROTOR_SPIN, Q))
    return force, ca.vertcat(roll, pitch, yaw)


def drag_force(velocity_body, rotor_speeds, P):
    """Lumped drag `F_A^b` (N), body axes (seed eq. 18, aerodynamic moments `M_A^b = 0`, eq. 19).

    `F_A = -rho*CT0*D^4*(n1^2 + n2^2 + n3^2 + n4^2)*Kc*V^b`, the seed's `C_T`
    read as the static coefficient `CT0`.
    """
    n_squared = sum(n**2 for n in ca.vertsplit(rotor_speeds))
    return -P.rho * P.CT0 * P.D**4 * n_squared * P.Kc * velocity_body


def allocation_matrix(P):
    """Static allocation matrix `G`: `[T, L, M, N] = G * [n1^2, n2^2, n3^2, n4^2]` at zero inflow (seed propeller model, docs/model.md "Model `quadrotor`").

    `T = T1 + T2 + T3 + T4` is the total thrust along `-z_b` (`F_T = [0, 0, -T]`),
    `[L, M, N]` the rotor moment of `rotor_forces_moments`. At rest (`V^b = 0`, so
    `V_a = 0`) the rotor model is `T_i = k*n_i^2`, `Q_i = kq*n_i^2` with
    `k = rho*D^4*CT0`, `kq = rho*D^5*CQ0`; the wrench is linear in the squared
    speeds and `G` is its Jacobian with respect to them:
    `G = [[k, k, k, k], (l/2)*k*[-1, -1, 1, 1], (l/2)*k*[1, -1, -1, 1], kq*[-1, 1, -1, 1]]`
    for the docs/model.md layout and spins.
    """
    squared_speeds = ca.SX.sym("n_squared", 4)
    force, moments = rotor_forces_moments(ca.sqrt(squared_speeds), ca.SX.zeros(3, 1), P)
    wrench = ca.vertcat(-force[2], moments)
    G = ca.jacobian(wrench, squared_speeds)
    if ca.depends_on(G, squared_speeds):
        raise ValueError(
            "allocation_matrix: the rotor wrench at zero inflow is not linear in the squared"
            " rotor speeds, so no static allocation matrix exists for this rotor model"
        )
    return G
