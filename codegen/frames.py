"""Frames and rotations: seed sections "Rotational Kinematics" and
"Translational Kinematics" (seed eq. 1, 10-17), docs/model.md "Frames and rotations".

Earth frame E is North-East-Down, body frame b is x forward, y right, z down;
Euler angles are Z-Y-X (yaw `psi`, pitch `theta`, roll `phi`). All functions
take and return CasADi SX expressions.
"""

import casadi as ca


def rotation_x(phi):
    """Elementary frame rotation about x by the roll angle `phi`.

    `R_x(phi) = [[1, 0, 0], [0, cos(phi), sin(phi)], [0, -sin(phi), cos(phi)]]`
    """
    c, s = ca.cos(phi), ca.sin(phi)
    return ca.blockcat([[1, 0, 0], [0, c, s], [0, -s, c]])


def rotation_y(theta):
    """Elementary frame rotation about y by the pitch angle `theta`.

    `R_y(theta) = [[cos(theta), 0, -sin(theta)], [0, 1, 0], [sin(theta), 0, cos(theta)]]`
    """
    c, s = ca.cos(theta), ca.sin(theta)
    return ca.blockcat([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def rotation_z(psi):
    """Elementary frame rotation about z by the yaw angle `psi`.

    `R_z(psi) = [[cos(psi), sin(psi), 0], [-sin(psi), cos(psi), 0], [0, 0, 1]]`
    """
    c, s = ca.cos(psi), ca.sin(psi)
    return ca.blockcat([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def rotation_earth_to_body(euler):
    """Rotation matrix `R_E^b` from NED earth axes to body axes (seed eq. 1 and 15).

    `R_E^b = R_x(phi) * R_y(theta) * R_z(psi)` for Z-Y-X Euler angles
    `Theta = [phi, theta, psi]`; a vector transforms as `p^b = R_E^b * p^E`.
    """
    phi, theta, psi = ca.vertsplit(euler)
    return ca.mtimes([rotation_x(phi), rotation_y(theta), rotation_z(psi)])


def rotation_body_to_earth(euler):
    """Rotation matrix `R_b^E = (R_E^b)^T` from body axes to NED earth axes (seed eq. 17).
    """
    return rotation_earth_to_body(euler).T


def euler_rate_matrix(euler):
    """Euler-rate matrix `H(Theta)` with `omega = H(Theta) * Theta_dot` (seed eq. 13).

    `H(Theta) = [[1, 0, -sin(theta)], [0, cos(phi), sin(phi)*cos(theta)], [0, -sin(phi), cos(phi)*cos(theta)]]`;
    it maps Euler-angle rates `[phi_dot, theta_dot, psi_dot]` to body rates `[p, q, r]`.
    `det H = cos(theta)`: singular at `theta = +-pi/2` (gimbal lock).
    """
    phi, theta, _psi = ca.vertsplit(euler)
    c_phi, s_phi = ca.cos(phi), ca.sin(phi)
    c_th, s_th = ca.cos(theta), ca.sin(theta)
    return ca.blockcat(
        [[1, 0, -s_th], [0, c_phi, s_phi * c_th], [0, -s_phi, c_phi * c_th]]
    )


def euler_rate_matrix_inverse(euler):
    """Inverse Euler-rate matrix `H(Theta)^-1` with `Theta_dot = H(Theta)^-1 * omega` (seed eq. 14).

    `H^-1 = [[1, sin(phi)*tan(theta), cos(phi)*tan(theta)], [0, cos(phi), -sin(phi)], [0, sin(phi)/cos(theta), cos(phi)/cos(theta)]]`;
    defined only where `cos(theta) != 0` (at `theta = +-pi/2` roll and yaw rates
    are not separately defined: gimbal lock, docs/model.md errata 8).
    """
    phi, theta, _psi = ca.vertsplit(euler)
    c_phi, s_phi = ca.cos(phi), ca.sin(phi)
    t_th, c_th = ca.tan(theta), ca.cos(theta)
    return ca.blockcat(
        [
            [1, s_phi * t_th, c_phi * t_th],
            [0, c_phi, -s_phi],
            [0, s_phi / c_th, c_phi / c_th],
        ]
    )


def euler_rates(euler, rates):
    """Rotational kinematics `Theta_dot = H(Theta)^-1 * omega` (seed eq. 14 and 21).

    `Theta_dot = [p + (q*sin(phi) + r*cos(phi))*tan(theta), q*cos(phi) - r*sin(phi), (q*sin(phi) + r*cos(phi))/cos(theta)]`
    """
    return ca.mtimes(euler_rate_matrix_inverse(euler), rates)


def velocity_ned(euler, velocity_body):
    """Ground velocity in NED earth axes `V^E = R_b^E * V^b` (seed eq. 16, 17 and 20).

    `V^E = [V_N, V_E, V_D]` is also the position rate `pE_dot` (air at rest, flat
    earth); `V^b = [u, v, w]` is the body-axis velocity.
    """
    return ca.mtimes(rotation_body_to_earth(euler), velocity_body)


def velocity_body(euler, velocity_ned):
    """Body-axis velocity from the NED ground velocity `V^b = R_E^b * V^E` (seed eq. 16 and 17, inverted).

    `R_E^b = R_x(phi) * R_y(theta) * R_z(psi)`: the inverse of `velocity_ned`
    (`R_b^E = (R_E^b)^T`). A trim for steady flight at a given `V^E` and heading
    `psi` sets the state's `[u, v, w]` with it.
    """
    return ca.mtimes(rotation_earth_to_body(euler), velocity_ned)


def velocity_body_tilt_derivatives(euler, velocity_ned):
    """Derivatives of `V^b = R_E^b(phi, theta, psi) * V^E` by roll and pitch, `[dV^b/dphi, dV^b/dtheta]` (3x2).

    `dV^b/dphi = R_x'(phi) * R_y(theta) * R_z(psi) * V^E` and
    `dV^b/dtheta = R_x(phi) * R_y'(theta) * R_z(psi) * V^E` (seed eq. 16 and 17
    differentiated), at fixed `V^E` and `psi`: the chain-rule column a Newton
    trim over `(phi, theta)` adds to `d(x_dot)/d(phi, theta)`.
    """
    angles = euler[0:2]
    return ca.jacobian(velocity_body(euler, velocity_ned), angles)


# Quaternion attitude (docs/model.md "Quaternion variant `quadrotor_quat`") ----------
#
# `quat = [q_w, q_x, q_y, q_z]`, scalar first, unit norm, Hamilton product;
# it rotates body vectors into the earth frame: `[0, v^E] = quat (x) [0, v^b] (x) quat*`.


def quaternion_product(a, b):
    """Hamilton product `a (x) b = [a_w*b_w - a_v.b_v, a_w*b_v + b_w*a_v + a_v x b_v]` of `[w, x, y, z]` quaternions."""
    a_w, a_v = a[0], a[1:4]
    b_w, b_v = b[0], b[1:4]
    return ca.vertcat(a_w * b_w - ca.dot(a_v, b_v), a_w * b_v + b_w * a_v + ca.cross(a_v, b_v))


def rotation_body_to_earth_quaternion(quat):
    """Rotation matrix `R_b^E(q)` from body axes to NED earth axes of the unit quaternion `q = [q_w, q_x, q_y, q_z]`.

    `[0, R_b^E v] = q (x) [0, v] (x) q*`:
    `R_b^E = [[1 - 2*(q_y^2 + q_z^2), 2*(q_x*q_y - q_w*q_z), 2*(q_x*q_z + q_w*q_y)],
    [2*(q_x*q_y + q_w*q_z), 1 - 2*(q_x^2 + q_z^2), 2*(q_y*q_z - q_w*q_x)],
    [2*(q_x*q_z - q_w*q_y), 2*(q_y*q_z + q_w*q_x), 1 - 2*(q_x^2 + q_y^2)]]`
    (the form that assumes `|q| = 1`).
    """
    q_w, q_x, q_y, q_z = ca.vertsplit(quat)
    return ca.blockcat(
        [
            [1 - 2 * (q_y**2 + q_z**2), 2 * (q_x * q_y - q_w * q_z), 2 * (q_x * q_z + q_w * q_y)],
            [2 * (q_x * q_y + q_w * q_z), 1 - 2 * (q_x**2 + q_z**2), 2 * (q_y * q_z - q_w * q_x)],
            [2 * (q_x * q_z - q_w * q_y), 2 * (q_y * q_z + q_w * q_x), 1 - 2 * (q_x**2 + q_y**2)],
        ]
    )


def rotation_earth_to_body_quaternion(quat):
    """Rotation matrix `R_E^b(q) = R_b^E(q)^T` from NED earth axes to body axes."""
    return rotation_body_to_earth_quaternion(quat).T


def quaternion_rates(quat, rates):
    """Quaternion kinematics `q_dot = 0.5 * q (x) [0, omega]`, `omega = [p, q, r]` the body rates.

    `q_w_dot = 0.5*(-q_x*p - q_y*q - q_z*r)`, `q_x_dot = 0.5*(q_w*p + q_y*r - q_z*q)`,
    `q_y_dot = 0.5*(q_w*q - q_x*r + q_z*p)`, `q_z_dot = 0.5*(q_w*r + q_x*q - q_y*p)`;
    defined at every attitude (no gimbal lock), and `q . q_dot = 0`, so `|q|` is
    constant along exact solutions.
    """
    return 0.5 * quaternion_product(quat, ca.vertcat(0, rates))


def velocity_ned_quaternion(quat, velocity_body):
    """Ground velocity in NED earth axes `V^E = R_b^E(q) * V^b`: the position rate `pE_dot` of the quaternion model."""
    return ca.mtimes(rotation_body_to_earth_quaternion(quat), velocity_body)


def euler_to_quaternion(euler):
    """Unit quaternion `[q_w, q_x, q_y, q_z]` of the Z-Y-X Euler angles `Theta = [phi, theta, psi]`.

    With half-angle cosines and sines `c_phi = cos(phi/2)`, `s_phi = sin(phi/2)`, ...:
    `q_w = c_phi*c_th*c_psi + s_phi*s_th*s_psi`, `q_x = s_phi*c_th*c_psi - c_phi*s_th*s_psi`,
    `q_y = c_phi*s_th*c_psi + s_phi*c_th*s_psi`, `q_z = c_phi*c_th*s_psi - s_phi*s_th*c_psi`,
    so that `R_b^E(q) = R_b^E(Theta)`. Defined for every angle, `theta = +-pi/2`
    included; `q` and `-q` are the same rotation, and this one has `q_w >= 0`
    when `|phi|, |theta|, |psi| <= pi/2`.
    """
    half = [0.5 * angle for angle in ca.vertsplit(euler)]
    (c_phi, c_th, c_psi) = (ca.cos(a) for a in half)
    (s_phi, s_th, s_psi) = (ca.sin(a) for a in half)
    return ca.vertcat(
        c_phi * c_th * c_psi + s_phi * s_th * s_psi,
        s_phi * c_th * c_psi - c_phi * s_th * s_psi,
        c_phi * s_th * c_psi + s_phi * c_th * s_psi,
        c_phi * c_th * s_psi - s_phi * s_th * c_psi,
    )


def quaternion_to_euler(quat):
    """Z-Y-X Euler angles `[phi, theta, psi]` (rad) of the quaternion `q = [q_w, q_x, q_y, q_z]`.

    Read off `R_b^E(q)`, whose bottom row is `[-s_th, s_phi*c_th, c_phi*c_th]`
    and whose first column is `c_th*[c_psi, s_psi, -s_th/c_th]`, written
    homogeneous in `q` (`|q|^2` in place of 1):
    `phi = atan2(2*(q_w*q_x + q_y*q_z), q_w^2 - q_x^2 - q_y^2 + q_z^2)`,
    `theta = atan2(2*(q_w*q_y - q_x*q_z), hypot(2*(q_w*q_x + q_y*q_z), q_w^2 - q_x^2 - q_y^2 + q_z^2))`,
    `psi = atan2(2*(q_w*q_z + q_x*q_y), q_w^2 + q_x^2 - q_y^2 - q_z^2)`.
    `phi, psi` in `[-pi, pi]`, `theta` in `[-pi/2, pi/2]`. Any non-zero `q` gives the
    angles of `q/|q|` (atan2 ignores a common positive scale), and `theta` is the
    atan2 of `sin(theta)` and `|cos(theta)|`, not `asin(sin(theta))`: accurate to
    rounding near `+-pi/2`, where `asin` loses half the digits, and no clamp to
    `[-1, 1]` is needed. At gimbal lock (`theta = +-pi/2`) only `phi - psi`
    (`+pi/2`) or `phi + psi` (`-pi/2`) is defined, and near it the rounding error
    of `phi` and `psi` grows like `1e-16/|cos(theta)|`.
    """
    q_w, q_x, q_y, q_z = ca.vertsplit(quat)
    sin_phi_cos_th = 2 * (q_w * q_x + q_y * q_z)
    cos_phi_cos_th = q_w**2 - q_x**2 - q_y**2 + q_z**2
    sin_th = 2 * (q_w * q_y - q_x * q_z)
    sin_psi_cos_th = 2 * (q_w * q_z + q_x * q_y)
    cos_psi_cos_th = q_w**2 + q_x**2 - q_y**2 - q_z**2
    return ca.vertcat(
        ca.atan2(sin_phi_cos_th, cos_phi_cos_th),
        ca.atan2(sin_th, ca.hypot(sin_phi_cos_th, cos_phi_cos_th)),
        ca.atan2(sin_psi_cos_th, cos_psi_cos_th),
    )
