"""Sampling-based model predictive control (MPPI) in numpy on dronegen's batch step.

    python crates/python/examples/mppi.py [--model hex_x] [--samples 512] [--horizon 25]

Flies the `hover-recovery` scenario (crates/sim: start at the origin rolled
20 deg, pitched 10 deg, turning at p, q, r = 1, -0.5, 0.3 rad/s; hold the
origin, heading 0) with an Euler-angle rotor-speed model. Every control
period (`--period`, s) it samples K rotor-speed sequences over H periods
around the warm-started plan, rolls all K out at once with one batch
`step` call per period of the horizon, weighs them by exp(-cost / lambda)
and applies the first input of the weighted plan; the plant is the same
model stepped at a quarter of the period. Rotor speeds are clipped to
[0, 1.6 x hover], the bounds of the TinyMPC controller (docs/mpc.md).

It prints the settling time (every later sample within 5 cm and 0.5 deg of
the reference) and the rollouts per second of the batch step.
"""

import argparse
import time

import numpy as np

import dronegen

# Scenario `hover-recovery` (crates/sim/src/scenario.rs).
PHI, THETA = np.radians(20.0), np.radians(10.0)
RATES = (1.0, -0.5, 0.3)


class Mppi:
    """MPPI over a model's rotor speeds: `samples` sequences of `horizon` steps of `period` s."""

    def __init__(self, model, samples, horizon, period, *, sigma=0.04, lam=1.0, seed=0):
        self.model, self.samples, self.horizon, self.period = model, samples, horizon, period
        _, self.hover = model.hover_trim()
        self.upper = 1.6 * self.hover
        self.sigma = sigma * self.hover
        self.lam = lam
        self.plan = np.tile(self.hover, (horizon, 1))
        self.rng = np.random.default_rng(seed)
        # State weights: position, attitude, body velocity, rates (Euler 12-state).
        self.q = np.array([40.0, 40.0, 40.0, 20.0, 20.0, 200.0, 4.0, 4.0, 4.0, 1.0, 1.0, 10.0])
        self.r = 0.5 / self.hover**2
        self.rollouts = 0
        self.rollout_time = 0.0

    def cost(self, x, u):
        return np.einsum("kj,j,kj->k", x, self.q, x) + np.einsum("kj,j,kj->k", u - self.hover, self.r, u - self.hover)

    def control(self, x):
        K, H = self.samples, self.horizon
        # Inputs step after step, (H, K, nu): each step's K inputs are one
        # C-contiguous block, read by the batch step without a copy.
        noise = self.rng.normal(0.0, 1.0, (H, K, self.model.nu)) * self.sigma
        noise[:, 0] = 0.0  # the warm-started plan itself is one of the samples
        inputs = np.clip(self.plan[:, None, :] + noise, 0.0, self.upper)
        states, ahead = np.tile(x, (K, 1)), np.empty((K, self.model.nx))
        cost = np.zeros(K)
        start = time.perf_counter()
        for t in range(H):
            self.model.step(states, inputs[t], self.period, out=ahead)
            states, ahead = ahead, states
            cost += self.cost(states, inputs[t])
        self.rollout_time += time.perf_counter() - start
        self.rollouts += K
        cost += 10.0 * self.cost(states, inputs[-1])
        weights = np.exp(-(cost - cost.min()) / self.lam)
        weights /= weights.sum()
        self.plan = np.einsum("k,hkj->hj", weights, inputs)
        u = self.plan[0].copy()
        self.plan = np.vstack([self.plan[1:], self.hover])
        return u


def fly(name="hex_x", samples=512, horizon=25, period=0.02, duration=4.0, seed=0):
    """Flies hover-recovery; returns `(times, states, inputs, controller)`."""
    model = dronegen.Model(name)
    if model.attitude != "euler" or model.model_type != "multirotor":
        raise ValueError(f"mppi.py flies an Euler-angle rotor-speed model, not {name}")
    controller = Mppi(model, samples, horizon, period, seed=seed)
    x = np.zeros(model.nx)
    x[3], x[4] = PHI, THETA
    x[9:12] = RATES
    substeps = 4
    times, states, inputs = [0.0], [x.copy()], []
    for k in range(int(round(duration / period))):
        u = controller.control(x)
        for _ in range(substeps):
            x = model.step(x, u, period / substeps)
        times.append((k + 1) * period)
        states.append(x.copy())
        inputs.append(u)
    return np.array(times), np.array(states), np.array(inputs), controller


def settling_time(times, states, position=0.05, attitude_deg=0.5):
    """The first time after which every sample is within `position` m and `attitude_deg` deg of the origin."""
    pos = np.linalg.norm(states[:, 0:3], axis=1)
    att = np.degrees(np.max(np.abs(np.angle(np.exp(1j * states[:, 3:6]))), axis=1))
    within = (pos <= position) & (att <= attitude_deg)
    if not within[-1]:
        return None
    last_out = np.flatnonzero(~within)
    return times[last_out[-1] + 1] if len(last_out) else times[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="hex_x")
    parser.add_argument("--samples", type=int, default=512)
    parser.add_argument("--horizon", type=int, default=25)
    parser.add_argument("--period", type=float, default=0.02)
    parser.add_argument("--duration", type=float, default=4.0)
    args = parser.parse_args()
    start = time.perf_counter()
    times, states, inputs, controller = fly(args.model, args.samples, args.horizon, args.period, args.duration)
    wall = time.perf_counter() - start
    settled = settling_time(times, states)
    final = states[-1]
    print(f"mppi: {args.model}, hover-recovery, K = {args.samples}, H = {args.horizon}, period {args.period * 1e3:g} ms")
    print(f"  settled (5 cm, 0.5 deg): {'never' if settled is None else f'{settled:.2f} s'}")
    print(f"  final position error {np.linalg.norm(final[:3]) * 100:.2f} cm,"
          f" attitude error {np.degrees(np.max(np.abs(final[3:6]))):.3f} deg")
    print(f"  rotor speeds {inputs.min():.1f} .. {inputs.max():.1f} rev/s (bounds 0 .. {controller.upper.max():.1f})")
    steps = controller.rollouts * controller.horizon
    print(f"  rollouts: {controller.rollouts / controller.rollout_time:,.0f} per second"
          f" ({steps / controller.rollout_time / 1e6:.2f} M steps/s in the batch step),"
          f" {wall / len(inputs) * 1e3:.2f} ms per control period in all")


if __name__ == "__main__":
    main()
