"""examples/mppi.py flies hover-recovery with the hexacopter and holds the rotor-speed bounds."""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples"))

import mppi  # noqa: E402


def test_mppi_settles_hover_recovery():
    times, states, inputs, controller = mppi.fly("hex_x", samples=256, horizon=25, duration=3.0)
    settled = mppi.settling_time(times, states)
    assert settled is not None and settled < 2.5, settled
    assert np.all(inputs >= 0.0) and np.all(inputs <= controller.upper)
    # It recovered from the scenario's initial attitude, rates and all.
    assert np.degrees(np.max(np.abs(states[0, 3:5]))) > 10.0


def test_settling_time_reads_the_last_excursion():
    times = np.arange(5.0)
    states = np.zeros((5, 12))
    states[3, 0] = 0.06  # one sample 6 cm out
    assert mppi.settling_time(times, states) == 4.0
    states[4, 5] = np.radians(1.0)  # the last sample out: never settled
    assert mppi.settling_time(times, states) is None
