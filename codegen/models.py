"""Full equations of motion and their linearization: seed sections "Full
Equations of Motion" (eq. 20-23) and "Linearization", docs/model.md models
`rigid_body`, `quadrotor` and `quadrotor_quat`, and the multirotor of any
rotor table (docs/model.md "Multirotors from a rotor table").

State `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]` in that order
(docs/model.md errata 9: the seed stacks `x_dot` in another order); the quaternion
model has `[p_n, p_e, p_d, q_w, q_x, q_y, q_z, u, v, w, p, q, r]`.
"""

from collections import namedtuple

import casadi as ca

from forces import drag_force, gravity_body, gravity_body_quaternion, rotor_forces_moments
from frames import euler_rates, quaternion_rates, velocity_ned, velocity_ned_quaternion
from momentum import (
    inertia_matrix,
    inertia_matrix_inverse,
    rotational_dynamics,
    rotor_angular_momentum,
    translational_dynamics,
)
from params import QUADROTOR_AIRFRAME, QuadrotorParams, RigidBodyParams, params_view


# An attitude representation: the NED velocity `R_b^E * V^b`, gravity in body
# axes and the attitude kinematics, each a function of the orientation (Euler
# angles or a quaternion) and of `V^b`, `(m, g)` or the body rates.
Attitude = namedtuple("Attitude", "velocity_ned gravity_body kinematics")
EULER_ATTITUDE = Attitude(velocity_ned, gravity_body, euler_rates)
QUATERNION_ATTITUDE = Attitude(velocity_ned_quaternion, gravity_body_quaternion, quaternion_rates)


def split_state(x):
    """Split the 12-state into position `pE`, Euler angles `Theta`, body velocity `V^b`, body rates `omega`."""
    return ca.vertsplit(x, [0, 3, 6, 9, 12])


def split_quaternion_state(x):
    """Split the 13-state of `quadrotor_quat` into `pE`, the quaternion `q`, `V^b`, `omega`."""
    return ca.vertsplit(x, [0, 3, 7, 10, 13])


def rigid_body_dynamics(x, u, params):
    """Rigid-body equations of motion `x_dot = f(x, u, params)` (seed eq. 20-23, no aerodynamics).

    Input `u = [X, Y, Z, L, M, N]` is the body-axis force `F` and moment from
    propulsion and controls, gravity excluded; `params = [m, g, Jx, Jy, Jz, Jxz]`.
    `pE_dot = R_b^E * V^b`; `Theta_dot = H(Theta)^-1 * omega`;
    `V_dot = (F + F_g^b)/m - omega x V^b` with `F_g^b = m*g*[-sin(theta), cos(theta)*sin(phi), cos(theta)*cos(phi)]`;
    `omega_dot = J^-1*([L, M, N] - omega x (J*omega))`, `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`.
    """
    P = RigidBodyParams(*ca.vertsplit(params))
    _position, euler, velocity, rates = split_state(x)
    force, moments = u[0:3], u[3:6]
    J = inertia_matrix(P.Jx, P.Jy, P.Jz, P.Jxz)
    J_inv = inertia_matrix_inverse(P.Jx, P.Jy, P.Jz, P.Jxz)
    total_force = force + gravity_body(euler, P.m, P.g)
    return ca.vertcat(
        velocity_ned(euler, velocity),
        euler_rates(euler, rates),
        translational_dynamics(velocity, rates, total_force, P.m),
        rotational_dynamics(rates, moments, J, J_inv, ca.SX.zeros(3, 1)),
    )


def quadrotor_dynamics(x, u, params):
    """Quadrotor equations of motion `x_dot = f(x, u, params)` (seed eq. 20-23 with the propeller momentum of problem 2).

    Input `u = [n1, n2, n3, n4]` (rev/s); `params = [m, g, Jx, Jy, Jz, Jxz, Jp, l, D, rho, CT0, CT1, CT2, CQ0, CQ1, CQ2, Kc]`.
    `pE_dot = R_b^E * V^b`; `Theta_dot = H(Theta)^-1 * omega`;
    `V_dot = (F_T + F_g^b + F_A)/m - omega x V^b`;
    `omega_dot = J^-1*([L, M, N] - omega x (J*omega + h_r))`, with
    rotor thrust `T_i = rho*D^4*(CT0*n_i^2 + CT1*n_i*V_a/D + CT2*(V_a/D)^2)` and torque
    `Q_i = rho*D^5*(CQ0*n_i^2 + CQ1*n_i*V_a/D + CQ2*(V_a/D)^2)`, inflow `V_a = -w`;
    `F_T = [0, 0, -(T1 + T2 + T3 + T4)]`, `L = (l/2)*(-T1 - T2 + T3 + T4)`,
    `M = (l/2)*(T1 - T2 - T3 + T4)`, `N = -Q1 + Q2 - Q3 + Q4`;
    gravity `F_g^b = m*g*[-sin(theta), cos(theta)*sin(phi), cos(theta)*cos(phi)]`;
    drag `F_A = -rho*CT0*D^4*(n1^2 + n2^2 + n3^2 + n4^2)*Kc*V^b`;
    rotor momentum `h_r = [0, 0, Jp*2*pi*(n1 - n2 + n3 - n4)]`.
    """
    P = QuadrotorParams(*ca.vertsplit(params))
    _position, euler, velocity, rates = split_state(x)
    return multirotor_equations(QUADROTOR_AIRFRAME, EULER_ATTITUDE, euler, velocity, rates, u, P)


def quadrotor_quat_dynamics(x, u, params):
    """Quadrotor equations of motion with a quaternion attitude `x_dot = f(x, u, params)` (docs/model.md "Quaternion variant `quadrotor_quat`").

    State `x = [p_n, p_e, p_d, q_w, q_x, q_y, q_z, u, v, w, p, q, r]`, `q = [q_w, q_x, q_y, q_z]`
    the unit quaternion rotating body vectors into NED; input and parameters as in `quadrotor`.
    `pE_dot = R_b^E(q) * V^b`; `q_dot = 0.5 * q (x) [0, omega]`;
    `V_dot = (F_T + F_g^b + F_A)/m - omega x V^b` with `F_g^b = R_E^b(q) * [0, 0, m*g]`;
    `omega_dot = J^-1*([L, M, N] - omega x (J*omega + h_r))`: the forces, moments and
    momentum balance of `quadrotor`, and no gimbal lock.
    """
    P = QuadrotorParams(*ca.vertsplit(params))
    _position, quat, velocity, rates = split_quaternion_state(x)
    return multirotor_equations(QUADROTOR_AIRFRAME, QUATERNION_ATTITUDE, quat, velocity, rates, u, P)


def multirotor_equations(airframe, attitude, orientation, velocity, rates, u, P):
    """`x_dot` of the multirotor `airframe` whose attitude `orientation` is represented as `attitude` says (seed eq. 20-23, problem 2).

    `[pE_dot, orientation_dot, V_dot, omega_dot]` with `pE_dot = R_b^E * V^b`,
    `V_dot = (F_T + F_g^b + F_A)/m - omega x V^b`,
    `omega_dot = J^-1*([L, M, N] - omega x (J*omega + h_r))`: the rotor wrench,
    drag and rotor momentum are sums over the airframe's rotor table, the same
    blocks for every attitude representation.
    """
    rotor_force, moments = rotor_forces_moments(airframe, u, velocity, P)
    total_force = rotor_force + attitude.gravity_body(orientation, P.m, P.g) + drag_force(velocity, u, P)
    J = inertia_matrix(P.Jx, P.Jy, P.Jz, P.Jxz)
    J_inv = inertia_matrix_inverse(P.Jx, P.Jy, P.Jz, P.Jxz)
    h_r = rotor_angular_momentum(airframe, u, P.Jp)
    return ca.vertcat(
        attitude.velocity_ned(orientation, velocity),
        attitude.kinematics(orientation, rates),
        translational_dynamics(velocity, rates, total_force, P.m),
        rotational_dynamics(rates, moments, J, J_inv, h_r),
    )


# Attitude representations by name: the attitude, how a state splits, the name of the kinematics.
ATTITUDES = {
    "euler": (EULER_ATTITUDE, split_state, "Z-Y-X Euler angles `Theta`, `Theta_dot = H(Theta)^-1 * omega`"),
    "quaternion": (
        QUATERNION_ATTITUDE, split_quaternion_state,
        "the unit quaternion `q` rotating body vectors into NED, `q_dot = 0.5 * q (x) [0, omega]`",
    ),
}


def multirotor_dynamics(airframe, attitude):
    """The function `dynamics(x, u, params)` of `airframe` (an `airframe.Airframe`) with the attitude `attitude` ("euler" or "quaternion").

    Its docstring states the model (it becomes the IR doc of `dynamics`).
    """
    representation, split, kinematics = ATTITUDES[attitude]
    view = params_view(airframe)
    labels = ", ".join(view._fields)
    count = airframe.rotor_count

    def dynamics(x, u, params):
        P = view(*ca.vertsplit(params))
        _position, orientation, velocity, rates = split(x)
        return multirotor_equations(airframe, representation, orientation, velocity, rates, u, P)

    dynamics.__doc__ = f"""Equations of motion `x_dot = f(x, u, params)` of the airframe `{airframe.name}` (codegen/airframes/{airframe.name}.toml), {count} rotors.

    Attitude: {kinematics}. Input `u = [n1, ..., n{count}]` (rev/s); `params = [{labels}]`.
    `pE_dot = R_b^E * V^b`; `V_dot = (F_T + F_g^b + F_A)/m - omega x V^b`;
    `omega_dot = J^-1*([L, M, N] - omega x (J*omega + h_r))`, the rotor wrench summed over the rotor table:
    `F_T = sum(T_i*a_i)`, `[L, M, N] = sum(r_i x (T_i*a_i) - k_i*Q_i*a_i)` (`a_i` the thrust axis, `k_i = +1`
    counter-clockwise, `-1` clockwise), thrust `T_i` and torque `Q_i` of the seed's propeller with the inflow
    `V_a = a_i . V^b`; drag `F_A = -rho*CT0*D^4*sum(n_i^2)*Kc*V^b`; rotor momentum `h_r = sum(Jp*2*pi*n_i*k_i*a_i)`.
    """
    dynamics.__name__ = f"{airframe.name}_{attitude}_dynamics"
    return dynamics


def linearization(xdot, x, u):
    """Jacobians `A = d(x_dot)/dx` and `B = d(x_dot)/du` (seed "Linearization", docs/model.md "Linearization").

    Symbolic in `(x, u, params)`, so valid at any point where `cos(theta) != 0`,
    not only at hover; structural zeros stay out of the sparsity pattern.
    """
    return ca.jacobian(xdot, x), ca.jacobian(xdot, u)
