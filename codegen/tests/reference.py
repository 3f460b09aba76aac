"""Hand-written numpy version of docs/model.md, independent of the CasADi derivation.

Written from docs/model.md in a different shape on purpose: the rotation from the
seed's expanded matrix, `H^-1` by a linear solve, `J^-1` by a linear solve,
thrust with the advance ratio `J = V_a/(n*D)` not multiplied out, moments as
cross products `r_i x F_i` over the rotor positions; for the quaternion model,
quaternion products where the derivation writes out matrices.
"""

import numpy as np

ROTOR_POSITIONS = np.array(  # (x, y) in units of l/2: FR, RR, RL, FL
    [[+1.0, +1.0], [-1.0, +1.0], [-1.0, -1.0], [+1.0, -1.0]]
)
SPIN = np.array([+1.0, -1.0, +1.0, -1.0])


def rotation_earth_to_body(phi, theta, psi):
    """The seed's expanded `R_E^b` ("Rotational Matrix from Earth Frame to Body Frame")."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    return np.array([
        [cp * ct, ct * sp, -st],
        [cp * sf * st - cf * sp, cf * cp + sf * sp * st, ct * sf],
        [sf * sp + cf * cp * st, cf * sp * st - cp * sf, cf * ct],
    ])


def euler_rate_matrix(phi, theta):
    return np.array([
        [1.0, 0.0, -np.sin(theta)],
        [0.0, np.cos(phi), np.sin(phi) * np.cos(theta)],
        [0.0, -np.sin(phi), np.cos(phi) * np.cos(theta)],
    ])


def inertia(Jx, Jy, Jz, Jxz):
    return np.array([[Jx, 0.0, -Jxz], [0.0, Jy, 0.0], [-Jxz, 0.0, Jz]])


def gravity_body(phi, theta, psi, m, g):
    return rotation_earth_to_body(phi, theta, psi) @ np.array([0.0, 0.0, m * g])


def thrust_torque(n, w, a):
    """Per-rotor T, Q from `C_T(J)`, `C_Q(J)` with `J = V_a/(n*D)`, `V_a = -w` (n != 0)."""
    n = np.asarray(n)
    Va = -w
    J = Va / (n * a["D"])
    CT = a["CT0"] + a["CT1"] * J + a["CT2"] * J**2
    CQ = a["CQ0"] + a["CQ1"] * J + a["CQ2"] * J**2
    T = a["rho"] * n**2 * a["D"] ** 4 * CT
    Q = a["rho"] * n**2 * a["D"] ** 5 * CQ
    return T, Q


def rotor_forces_moments(n, w, a):
    T, Q = thrust_torque(n, w, a)
    force = np.zeros(3, dtype=T.dtype)
    moment = np.zeros(3, dtype=T.dtype)
    for i in range(4):
        r_i = np.array([*(a["l"] / 2 * ROTOR_POSITIONS[i]), 0.0])
        F_i = np.array([0.0, 0.0, -T[i]])
        force += F_i
        moment += np.cross(r_i, F_i) + np.array([0.0, 0.0, -SPIN[i] * Q[i]])
    return force, moment


def drag(V, n, a):
    return -a["rho"] * a["CT0"] * a["D"] ** 4 * np.sum(np.square(n)) * a["Kc"] * np.asarray(V)


def rotor_momentum(n, a):
    return np.array([0.0, 0.0, a["Jp"] * np.sum(SPIN * 2 * np.pi * np.asarray(n))], dtype=np.asarray(n).dtype)


def rigid_body_xdot(x, force, moment, a):
    """Seed eq. 20-23: `x_dot` for a body force (gravity excluded) and moment, optional rotor momentum."""
    return _xdot(x, force, moment, a, np.zeros(3))


def _xdot(x, force, moment, a, h_r):
    phi, theta, psi = x[3:6]
    V, omega = x[6:9], x[9:12]
    R = rotation_earth_to_body(phi, theta, psi)
    J = inertia(a["Jx"], a["Jy"], a["Jz"], a["Jxz"])
    F = force + gravity_body(phi, theta, psi, a["m"], a["g"])
    return np.concatenate([
        R.T @ V,
        np.linalg.solve(euler_rate_matrix(phi, theta), omega),
        F / a["m"] - np.cross(omega, V),
        np.linalg.solve(J, moment - np.cross(omega, J @ omega + h_r)),
    ])


def quadrotor_xdot(x, n, a):
    """docs/model.md quadrotor equations of motion."""
    V = x[6:9]
    F_T, moment = rotor_forces_moments(n, V[2], a)
    return _xdot(x, F_T + drag(V, n, a), moment, a, rotor_momentum(n, a))


def complex_step(f, z, h=1e-30):
    """Jacobian of `f` at real `z` by complex steps: exact to round-off, no cancellation.

    `f` must be analytic and written with operations that carry complex numbers
    (everything in this module is).
    """
    z = np.asarray(z, float)
    columns = []
    for j in range(z.size):
        zc = z.astype(complex)
        zc[j] += 1j * h
        columns.append(np.imag(f(zc)) / h)
    return np.stack(columns, axis=1)


def central_difference(f, z, h):
    """Jacobian of `f` at `z` by central differences with steps `h` (array or scalar)."""
    z = np.asarray(z, float)
    h = np.broadcast_to(h, z.shape)
    columns = []
    for j in range(z.size):
        e = np.zeros_like(z)
        e[j] = h[j]
        columns.append((f(z + e) - f(z - e)) / (2 * h[j]))
    return np.stack(columns, axis=1)


# The quaternion model (docs/model.md "Quaternion variant `quadrotor_quat`"), written
# with quaternion products where the derivation writes out matrices: the
# rotation as `q (x) [0, v] (x) q*`, the kinematics as a 4x4 matrix of the rates,
# the conversion from Euler angles as a product of three elementary quaternions.

def quaternion_multiply(a, b):
    """Hamilton product of `[w, x, y, z]` quaternions, from the 4x4 left-multiplication matrix of `a`."""
    w, x, y, z = a
    left = np.array([
        [w, -x, -y, -z],
        [x, w, -z, y],
        [y, z, w, -x],
        [z, -y, x, w],
    ])
    return left @ np.asarray(b)


def quaternion_conjugate(q):
    return np.array([q[0], -q[1], -q[2], -q[3]])


def rotate_body_to_earth(q, v):
    """`v^E` from `[0, v^E] = q (x) [0, v^b] (x) q*` (unit `q`)."""
    pure = np.concatenate([np.zeros(1, dtype=np.asarray(v).dtype), v])
    return quaternion_multiply(quaternion_multiply(q, pure), quaternion_conjugate(q))[1:]


def rotation_body_to_earth_quat(q):
    """`R_b^E(q)`, column by column: the images of the body axes.

    docs/model.md writes the diagonal as `1 - 2*(...)`, which uses `|q| = 1`; off
    the unit sphere (where the Jacobian's quaternion columns differentiate it)
    that matrix is the sandwich product plus `(1 - |q|^2) * I`, so the same
    extension is taken here.
    """
    sandwich = np.stack([rotate_body_to_earth(q, e) for e in np.eye(3)], axis=1)
    return sandwich + (1.0 - np.dot(q, q)) * np.eye(3)


def quaternion_rate_matrix(omega):
    """`Omega(omega)` with `q_dot = 0.5 * Omega(omega) * q` (right multiplication by `[0, omega]`)."""
    p, q, r = omega
    return np.array([
        [0.0, -p, -q, -r],
        [p, 0.0, r, -q],
        [q, -r, 0.0, p],
        [r, q, -p, 0.0],
    ], dtype=np.asarray(omega).dtype)


def axis_quaternion(axis, angle):
    """The quaternion of a rotation by `angle` about the unit `axis` (an active rotation)."""
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * np.asarray(axis, float)])


def euler_to_quaternion(phi, theta, psi):
    """Z-Y-X: `R_b^E = Rot_z(psi) Rot_y(theta) Rot_x(phi)` (active rotations), so `q = q_z (x) q_y (x) q_x`."""
    return quaternion_multiply(
        quaternion_multiply(axis_quaternion([0, 0, 1], psi), axis_quaternion([0, 1, 0], theta)),
        axis_quaternion([1, 0, 0], phi),
    )


def quaternion_to_euler(q):
    """Z-Y-X angles read off `R_b^E(q) = R_E^b(Theta)^T` with numpy's `arcsin`/`arctan2`."""
    q = np.asarray(q) / np.linalg.norm(q)
    R = np.stack([rotate_body_to_earth(q, e) for e in np.eye(3)], axis=1)
    return np.array([
        np.arctan2(R[2, 1], R[2, 2]),
        np.arcsin(np.clip(-R[2, 0], -1.0, 1.0)),
        np.arctan2(R[1, 0], R[0, 0]),
    ])


def quadrotor_quat_xdot(x, n, a):
    """docs/model.md quaternion variant: the quadrotor's forces and moments, attitude from `q`."""
    q, V, omega = x[3:7], x[7:10], x[10:13]
    R_bE = rotation_body_to_earth_quat(q)
    F_T, moment = rotor_forces_moments(n, V[2], a)
    J = inertia(a["Jx"], a["Jy"], a["Jz"], a["Jxz"])
    F = F_T + drag(V, n, a) + R_bE.T @ np.array([0.0, 0.0, a["m"] * a["g"]])
    h_r = rotor_momentum(n, a)
    return np.concatenate([
        R_bE @ V,
        0.5 * quaternion_rate_matrix(omega) @ q,
        F / a["m"] - np.cross(omega, V),
        np.linalg.solve(J, moment - np.cross(omega, J @ omega + h_r)),
    ])
