"""Momentum balance in the body frame: seed section "Translational and Angular
Moment Balance in the Body Frame" (eq. 3-9, problems 1-2, "The Inertial
Matrix"), docs/model.md equations of motion.

All functions take and return CasADi SX expressions.
"""

import math

import casadi as ca

from forces import linear_combination


def inertia_matrix(Jx, Jy, Jz, Jxz):
    """Inertia matrix `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]` (seed "The Inertial Matrix")."""
    return ca.blockcat([[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]])


def inertia_matrix_inverse(Jx, Jy, Jz, Jxz):
    """Inverse inertia `J^-1 = [[Jz/G, 0, Jxz/G], [0, 1/Jy, 0], [Jxz/G, 0, Jx/G]]`, `G = Jx*Jz - Jxz^2`.

    Written out so that the structural zeros of `J` stay zeros (docs/model.md
    errata 2: the moments are scaled by `J^-1`).
    """
    G = Jx * Jz - Jxz**2
    return ca.blockcat([[Jz / G, 0, Jxz / G], [0, 1 / Jy, 0], [Jxz / G, 0, Jx / G]])


def rotor_angular_momentum(airframe, rotor_speeds, Jp):
    """Spin angular momentum of the rotors `h_r = sum(Jp*2*pi*n_i*k_i*a_i)` (kg m^2/s), body axes.

    Rotor i turns at `2*pi*n_i` rad/s about `k_i*a_i`: `a_i` its thrust axis,
    `k_i = +1` counter-clockwise seen from where the thrust points, `-1`
    clockwise. A vector (docs/model.md errata 1: the seed adds it as a
    scalar); along `z_b` when every axis is.
    """
    components = []
    for j in range(3):
        spin_sum = linear_combination([r.turning * r.axis[j] for r in airframe.rotors], ca.vertsplit(rotor_speeds))
        components.append(0 if spin_sum is None else 2 * math.pi * Jp * spin_sum)
    return ca.vertcat(*components)


def angular_momentum_total(airframe, rates, rotor_speeds, P):
    """Total angular momentum `H_total = J*omega + h_r` (kg m^2/s), body axes (seed problem 1).

    `J*omega` is the airframe's (seed eq. 4), `h_r` the rotors' spin momentum
    of `rotor_angular_momentum`, a vector (docs/model.md errata 1).
    """
    J = inertia_matrix(P.Jx, P.Jy, P.Jz, P.Jxz)
    return ca.mtimes(J, rates) + rotor_angular_momentum(airframe, rotor_speeds, P.Jp)


def translational_dynamics(velocity_body, rates, force, m):
    """Translational momentum balance in body axes `V_dot = F/m - omega x V^b` (seed eq. 8, 22).

    `force` is the total external force in body axes (gravity included).
    """
    return force / m - ca.cross(rates, velocity_body)


def rotational_dynamics(rates, moments, inertia, inertia_inverse, rotor_momentum):
    """Angular momentum balance `omega_dot = J^-1*([L, M, N] - omega x (J*omega + h_r))` (seed eq. 9, 23, problem 2).

    `h_r` is the rotor spin momentum (zero for the rigid body); its rate
    `d(h_r)/dt` is neglected because the rotor speeds are inputs.
    """
    momentum = ca.mtimes(inertia, rates) + rotor_momentum
    return ca.mtimes(inertia_inverse, moments - ca.cross(rates, momentum))
