"""Discrete time: one classical Runge-Kutta step of a model's dynamics and its
Jacobians (docs/model.md "Discrete step").

Generic over the model: `dynamics(x, u, params)` is any of `models`'s
equations of motion, composed four times symbolically, so the step and its
Jacobians are exact functions of `(x, u, params, dt)`, not a finite
difference and not a chain rule done at run time.
"""

import casadi as ca


def rk4_step(dynamics, x, u, params, dt):
    """One classical Runge-Kutta step `x_next = x + dt/6 * (k1 + 2*k2 + 2*k3 + k4)` (docs/model.md "Discrete step").

    `k1 = f(x, u)`, `k2 = f(x + dt/2*k1, u)`, `k3 = f(x + dt/2*k2, u)`, `k4 = f(x + dt*k3, u)`,
    with `f` the model's `x_dot = f(x, u, params)` and the input `u` held over the step
    (zero-order hold); `dt` in seconds.
    """

    def f(state):
        return dynamics(state, u, params)

    k1 = f(x)
    k2 = f(x + dt / 2 * k1)
    k3 = f(x + dt / 2 * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def step_jacobians(x_next, x, u):
    """Jacobians `F = d(x_next)/dx` and `G = d(x_next)/du` of one step (docs/model.md "Discrete step").

    Differentiated symbolically through the four stages, so exact to rounding
    wherever the model's `f` is differentiable (`cos(theta) != 0` at every
    stage for the Euler-angle models); structural zeros stay out of the pattern.
    """
    return ca.jacobian(x_next, x), ca.jacobian(x_next, u)
