//! Index constants and labels of the state and input vectors (MODEL.md order).

/// The 12-entry state `x = [p_n, p_e, p_d, phi, theta, psi, u, v, w, p, q, r]`
/// shared by both models; `x_dot` has the same order.
pub mod state {
    /// Number of states.
    pub const LEN: usize = 12;
    /// North position (m), NED.
    pub const P_N: usize = 0;
    /// East position (m), NED.
    pub const P_E: usize = 1;
    /// Down position (m), NED: altitude is `-p_d`.
    pub const P_D: usize = 2;
    /// Roll angle `phi` (rad).
    pub const PHI: usize = 3;
    /// Pitch angle `theta` (rad); the kinematics are singular at `±pi/2`.
    pub const THETA: usize = 4;
    /// Yaw angle `psi` (rad).
    pub const PSI: usize = 5;
    /// Body x velocity `u` (m/s).
    pub const U: usize = 6;
    /// Body y velocity `v` (m/s).
    pub const V: usize = 7;
    /// Body z velocity `w` (m/s), positive down.
    pub const W: usize = 8;
    /// Roll rate `p` (rad/s).
    pub const P: usize = 9;
    /// Pitch rate `q` (rad/s).
    pub const Q: usize = 10;
    /// Yaw rate `r` (rad/s).
    pub const R: usize = 11;
    /// Labels, as in the IR and MODEL.md.
    pub const LABELS: [&str; LEN] = [
        "p_n", "p_e", "p_d", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
    ];
    /// SI units of each state.
    pub const UNITS: [&str; LEN] = [
        "m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s",
    ];
}

/// The quadrotor input `u = [n1, n2, n3, n4]`: rotor speeds in rev/s, each `>= 0`.
pub mod rotor {
    /// Number of rotors.
    pub const COUNT: usize = 4;
    /// Labels, as in the IR and MODEL.md.
    pub const LABELS: [&str; COUNT] = ["n1", "n2", "n3", "n4"];
    /// Unit of each rotor speed (revolutions per second).
    pub const UNIT: &str = "rev/s";
    /// Spin direction `s_i`: rotor `i` spins about `s_i * z_b` (1 and 3 clockwise
    /// seen from above, 2 and 4 counter-clockwise).
    pub const SPIN: [f64; COUNT] = [1.0, -1.0, 1.0, -1.0];
    /// Rotor position `(x, y)` in body axes, in units of `l/2`: front-right,
    /// rear-right, rear-left, front-left.
    pub const POSITION: [[f64; 2]; COUNT] = [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]];
}

/// The rigid-body input `u = [X, Y, Z, L, M, N]`: body-axis force (N) and
/// moment (N m) from propulsion and controls, gravity excluded.
pub mod wrench {
    /// Number of inputs.
    pub const LEN: usize = 6;
    /// Force along body x (N).
    pub const X: usize = 0;
    /// Force along body y (N).
    pub const Y: usize = 1;
    /// Force along body z (N), positive down.
    pub const Z: usize = 2;
    /// Rolling moment (N m).
    pub const L: usize = 3;
    /// Pitching moment (N m).
    pub const M: usize = 4;
    /// Yawing moment (N m).
    pub const N: usize = 5;
    /// Labels, as in the IR and MODEL.md.
    pub const LABELS: [&str; LEN] = ["X", "Y", "Z", "L", "M", "N"];
    /// SI units of each input.
    pub const UNITS: [&str; LEN] = ["N", "N", "N", "N m", "N m", "N m"];
}
