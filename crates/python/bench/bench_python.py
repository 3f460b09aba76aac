"""The Python package's cost against its anchors, for `make bench` (after criterion's run).

    python crates/python/bench/bench_python.py [--states N]

Per call (one state of the seed quadrotor): `Model.dynamics` and
`Model.dynamics_and_jacobians` against CasADi's Python call of the same
functions (the `casadi.Function`s the IR is exported from, numpy in, DM out).
Per state of a batch of N (10^5) states: `Model.dynamics` on `(N, 12)` (into a
new array, and into a preallocated `out=`)
against the Rust batch of the same N read from this run's criterion
estimates (`large_batch/rust_batch`, `large_batch/rust_any_model`), CasADi's
`map` of the same function (serial), and the numpy reference vectorized
over the batch (docs/model.md written with numpy broadcasting, checked here
against codegen/tests/reference.py before it is timed). Each Python time is
the best of 7 repeats of a timed loop; the table gives ns per call or per
state and the ratios the issue asks for.
"""

import argparse
import json
import os
import sys
import timeit

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "codegen"))
sys.path.insert(0, os.path.join(ROOT, "codegen", "tests"))

import casadi as ca  # noqa: E402

import dronegen  # noqa: E402
import export  # noqa: E402
import ir  # noqa: E402
import reference  # noqa: E402

MODEL = "quadrotor"


def best(call, number):
    """Seconds per call: the best of 7 repeats of `number` calls."""
    return min(timeit.repeat(call, number=number, repeat=7)) / number


def criterion_ns(group, bench):
    """The median of criterion's estimate of `group/bench`, ns per iteration, or None."""
    base = os.environ.get("CRITERION_HOME") or os.path.join(
        os.environ.get("CARGO_TARGET_DIR") or os.path.join(ROOT, "target"), "criterion")
    path = os.path.join(base, group, bench, "new", "estimates.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"]


def xdot_vectorized(table, X, U, a):
    """docs/model.md's Euler-angle equations of motion for N states at once (numpy broadcasting)."""
    phi, theta, psi = X[:, 3], X[:, 4], X[:, 5]
    V, w = X[:, 6:9], X[:, 9:12]
    cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    R = np.stack([
        np.stack([cp * ct, ct * sp, -st], axis=1),
        np.stack([cp * sf * st - cf * sp, cf * cp + sf * sp * st, ct * sf], axis=1),
        np.stack([sf * sp + cf * cp * st, cf * sp * st - cp * sf, cf * ct], axis=1),
    ], axis=1)  # R_E^b, (N, 3, 3)
    p_dot = np.einsum("nji,nj->ni", R, V)
    p, q, r = w[:, 0], w[:, 1], w[:, 2]
    euler_dot = np.stack([
        p + (q * sf + r * cf) * st / ct,
        q * cf - r * sf,
        (q * sf + r * cf) / ct,
    ], axis=1)
    axes, turning = table.axes, table.turning
    positions = np.array(table.positions(a))
    Va = V @ axes.T
    J_adv = Va / (U * a["D"])
    CT = a["CT0"] + a["CT1"] * J_adv + a["CT2"] * J_adv**2
    CQ = a["CQ0"] + a["CQ1"] * J_adv + a["CQ2"] * J_adv**2
    T = a["rho"] * U**2 * a["D"] ** 4 * CT
    Q = a["rho"] * U**2 * a["D"] ** 5 * CQ
    force = T @ axes
    moment = T @ np.cross(positions, axes) - (turning * Q) @ axes
    drag = -a["rho"] * a["CT0"] * a["D"] ** 4 * np.sum(U**2, axis=1)[:, None] * a["Kc"] * V
    gravity = a["m"] * a["g"] * R[:, :, 2]
    V_dot = (force + drag + gravity) / a["m"] - np.cross(w, V)
    J = reference.inertia(a["Jx"], a["Jy"], a["Jz"], a["Jxz"])
    h_r = a["Jp"] * 2 * np.pi * (U * turning) @ axes
    w_dot = np.linalg.solve(J, (moment - np.cross(w, w @ J.T + h_r)).T).T
    return np.concatenate([p_dot, euler_dot, V_dot, w_dot], axis=1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=100_000)
    args = parser.parse_args()
    N = args.states

    model = dronegen.Model(MODEL)
    x_h, u_h = model.hover_trim()
    rng = np.random.default_rng(0)
    x = x_h + rng.normal(0.0, 0.05, model.nx)
    u = u_h * rng.uniform(0.9, 1.1, model.nu)
    a = model.params
    p = np.array(list(a.values()))
    specs = {spec.name: spec for spec in export.quadrotor_model().functions}
    casadi_f = ir.build_casadi_function(specs["dynamics"])
    casadi_fab = ir.build_casadi_function(specs["dynamics_and_jacobians"])
    np.testing.assert_allclose(np.array(casadi_f(x, u, p)).ravel(), model.dynamics(x, u), rtol=1e-12, atol=1e-12)

    rows = []
    t_f = best(lambda: model.dynamics(x, u), 20_000)
    t_fab = best(lambda: model.dynamics_and_jacobians(x, u), 5_000)
    c_f = best(lambda: casadi_f(x, u, p), 2_000)
    c_fab = best(lambda: casadi_fab(x, u, p), 1_000)
    rows.append(("per call: dynamics", t_f, [("CasADi Python call", c_f)]))
    rows.append(("per call: dynamics_and_jacobians", t_fab, [("CasADi Python call", c_fab)]))

    X = x_h + rng.normal(0.0, 0.05, (N, model.nx))
    U = u_h * rng.uniform(0.9, 1.1, (N, model.nu))
    table = reference.Multirotor(model.airframe)
    for k in range(5):
        np.testing.assert_allclose(xdot_vectorized(table, X[k:k + 1], U[k:k + 1], a)[0],
                                   table.xdot(X[k], U[k], a), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(xdot_vectorized(table, X, U, a), model.dynamics(X, U), rtol=1e-10, atol=1e-10)
    t_batch = best(lambda: model.dynamics(X, U), 3) / N
    out = np.empty((N, model.nx))
    t_out = best(lambda: model.dynamics(X, U, out=out), 3) / N
    casadi_map = casadi_f.map(N, "serial")
    Xt, Ut = np.ascontiguousarray(X.T), np.ascontiguousarray(U.T)
    c_map = best(lambda: casadi_map(Xt, Ut, p), 1) / N
    numpy_ref = best(lambda: xdot_vectorized(table, X, U, a), 1) / N
    anchors = [("CasADi map (serial)", c_map), ("numpy reference, vectorized", numpy_ref)]
    for bench, label in (("rust_batch", "Rust batch (typed)"), ("rust_any_model", "Rust batch (AnyModel, checked)")):
        ns = criterion_ns("large_batch", bench)
        if ns is not None:
            anchors.append((label, ns * 1e-9 / 100_000))
    rows.append((f"batch of {N}: dynamics, per state", t_batch, anchors))
    rows.append((f"batch of {N}: dynamics into out=, per state", t_out, anchors[2:]))

    print(f"Python package `dronegen` ({MODEL}, numpy {np.__version__}, casadi {ca.__version__})")
    print(f"{'':<44}{'ns':>10}   against")
    for label, t, against in rows:
        print(f"{label:<44}{t * 1e9:>10.1f}")
        for name, other in against:
            print(f"{'  ' + name:<44}{other * 1e9:>10.1f}   dronegen is {t / other:.3f}x its time")


if __name__ == "__main__":
    main()
