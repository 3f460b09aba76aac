"""Hand-written numpy version of docs/model.md, independent of the CasADi derivation.

Written from docs/model.md in a different shape on purpose: the rotation from the
seed's expanded matrix, `H^-1` by a linear solve, `J^-1` by a linear solve,
thrust with the advance ratio `J = V_a/(n*D)` not multiplied out, moments as
cross products `r_i x F_i` over the rotor positions, one rotor at a time; for
the quaternion model, quaternion products where the derivation writes out
matrices.

The rotor table is read here from the airframe file itself
(`codegen/airframes/NAME.toml`, with `tomllib`), not through the derivation's
loader: `Multirotor(NAME)` is the model of that file (docs/model.md
"Multirotors from a rotor table"), and the module-level quadrotor functions
are those of `quadrotor.toml`.
"""

import os
import tomllib

import numpy as np

AIRFRAMES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "airframes")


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


class Multirotor:
    """The multirotor of `codegen/airframes/NAME.toml`: rotor i at `r_i`, unit thrust axis `a_i`,
    turning `k_i = +1` counter-clockwise (seen from where the thrust points), `-1` clockwise.

    Positions in metres are the parameters `x_i, y_i, z_i` of the parameter
    dict; a position unit `NAME/K` scales the file's numbers by `a[NAME]/K`.
    """

    def __init__(self, name):
        with open(os.path.join(AIRFRAMES, f"{name}.toml"), "rb") as f:
            data = tomllib.load(f)
        self.name = name
        self.unit = data["geometry"]["position_unit"]
        rows = data["rotor"]
        self.count = len(rows)
        self.file_positions = np.array([row["position"] for row in rows], dtype=float)
        self.axes = np.array([row["axis"] for row in rows], dtype=float)
        self.turning = np.array([{"ccw": 1.0, "cw": -1.0}[row["direction"]] for row in rows])

    def positions(self, a):
        """`r_i` (m), one row per rotor."""
        if self.unit == "m":
            return [np.array([a[f"{c}{i + 1}"] for c in "xyz"]) for i in range(self.count)]
        name, _, divisor = self.unit.partition("/")
        return [a[name] / float(divisor or 1) * p for p in self.file_positions]

    def thrust_torque(self, n, V, a):
        """Per-rotor T, Q from `C_T(J)`, `C_Q(J)` with `J = V_a/(n*D)`, `V_a = a_i . V` (n != 0)."""
        n = np.asarray(n)
        Va = np.array([axis @ np.asarray(V) for axis in self.axes])
        J = Va / (n * a["D"])
        CT = a["CT0"] + a["CT1"] * J + a["CT2"] * J**2
        CQ = a["CQ0"] + a["CQ1"] * J + a["CQ2"] * J**2
        T = a["rho"] * n**2 * a["D"] ** 4 * CT
        Q = a["rho"] * n**2 * a["D"] ** 5 * CQ
        return T, Q

    def forces_moments(self, n, V, a):
        """`F_T = sum(F_i)`, `F_i = T_i a_i`; `[L, M, N] = sum(r_i x F_i - k_i Q_i a_i)`."""
        T, Q = self.thrust_torque(n, V, a)
        force = np.zeros(3, dtype=T.dtype)
        moment = np.zeros(3, dtype=T.dtype)
        for r_i, a_i, k_i, T_i, Q_i in zip(self.positions(a), self.axes, self.turning, T, Q):
            F_i = T_i * a_i
            force += F_i
            moment += np.cross(r_i, F_i) - k_i * Q_i * a_i
        return force, moment

    def rotor_momentum(self, n, a):
        """`h_r = sum(Jp * 2*pi*n_i * k_i a_i)`: rotor i turns about `k_i a_i`."""
        n = np.asarray(n)
        h = np.zeros(3, dtype=np.result_type(n, a["Jp"]))
        for n_i, a_i, k_i in zip(n, self.axes, self.turning):
            h += a["Jp"] * 2 * np.pi * n_i * k_i * a_i
        return h

    def xdot(self, x, n, a):
        """docs/model.md equations of motion with Euler angles, this rotor table."""
        V = x[6:9]
        F_T, moment = self.forces_moments(n, V, a)
        return _xdot(x, F_T + drag(V, n, a), moment, a, self.rotor_momentum(n, a))

    def quat_xdot(self, x, n, a):
        """docs/model.md equations of motion with a quaternion attitude, this rotor table."""
        q, V, omega = x[3:7], x[7:10], x[10:13]
        R_bE = rotation_body_to_earth_quat(q)
        F_T, moment = self.forces_moments(n, V, a)
        J = inertia(a["Jx"], a["Jy"], a["Jz"], a["Jxz"])
        F = F_T + drag(V, n, a) + R_bE.T @ np.array([0.0, 0.0, a["m"] * a["g"]])
        h_r = self.rotor_momentum(n, a)
        return np.concatenate([
            R_bE @ V,
            0.5 * quaternion_rate_matrix(omega) @ q,
            F / a["m"] - np.cross(omega, V),
            np.linalg.solve(J, moment - np.cross(omega, J @ omega + h_r)),
        ])


QUADROTOR = Multirotor("quadrotor")


def thrust_torque(n, V, a):
    """The quadrotor's per-rotor T, Q at body velocity `V`."""
    return QUADROTOR.thrust_torque(n, V, a)


def rotor_forces_moments(n, V, a):
    """The quadrotor's rotor force and moment at body velocity `V`."""
    return QUADROTOR.forces_moments(n, V, a)


def drag(V, n, a):
    return -a["rho"] * a["CT0"] * a["D"] ** 4 * np.sum(np.square(n)) * a["Kc"] * np.asarray(V)


def rotor_momentum(n, a):
    """The quadrotor's rotor momentum."""
    return QUADROTOR.rotor_momentum(n, a)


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
    return QUADROTOR.xdot(x, n, a)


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
    return QUADROTOR.quat_xdot(x, n, a)
