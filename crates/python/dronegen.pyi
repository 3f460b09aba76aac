"""dronegen: quadrotor and multirotor flight dynamics generated from a CasADi derivation.

Every model the generated crate compiles (``models()``), by name, over numpy:
the derivative ``f = dx/dt``, its Jacobians ``A = df/dx`` and ``B = df/du``,
the RK4 step and its Jacobians ``F = dx_next/dx`` and ``G = dx_next/du``.

Arrays are C-contiguous (row-major): ``A[i, j] = df_i/dx_j``. A call with
``x`` of shape ``(nx,)`` and ``u`` of shape ``(nu,)`` evaluates one point; with
``x`` of shape ``(N, nx)`` and ``u`` of shape ``(N, nu)`` it evaluates ``N``
points in one call with the GIL released, and every result gains a leading
axis of length ``N``. Arguments of the model's dtype, C-contiguous, are read
without a copy; other real dtypes, layouts and sequences are converted by
numpy. Every call checks its points with the model's rules (finite values,
no gimbal lock for an Euler-angle state, a unit quaternion, no negative
rotor speed) and raises ``ValueError`` naming the entry (and the row of a
batch); a wrong shape raises ``ValueError`` naming the argument and both
shapes; a non-real argument raises ``TypeError``.

``precision="f32"`` evaluates the single-precision twin (what a flight
controller runs): the parameters validated in f64, rounded once to f32 and
validated again; arrays in and out are float32. Each entry of an f32 result
is within 32 * 2**-24 of the f64 result, relative to the largest magnitude
of that output (docs/f32.md gives the per-entry analysis).
"""

from typing import Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.ArrayLike, Sequence[float]]

def models() -> list[str]:
    """The names of the compiled models, for ``Model(name)``."""

class Model:
    """One model with its parameters, validated once.

    ``params`` sets parameters by name over the model's defaults (docs/model.md
    names and SI units); an unknown name, a value that breaks a rule of the
    model (negative mass, overlapping rotor discs, ...) or an unknown model
    raises ``ValueError`` with the one-line message of the CLI.
    """

    def __init__(
        self, name: str, params: Optional[Mapping[str, float]] = None, precision: str = "f64"
    ) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def precision(self) -> str:
        """``"f64"`` or ``"f32"``."""
    @property
    def dtype(self) -> str:
        """``"float64"`` or ``"float32"``: the dtype of every array in and out."""
    @property
    def model_type(self) -> str:
        """``"multirotor"`` (rotor speeds in rev/s) or ``"rigid_body"`` (body force and moment)."""
    @property
    def attitude(self) -> str:
        """``"euler"`` (Z-Y-X angles) or ``"quaternion"``."""
    @property
    def airframe(self) -> Optional[str]:
        """A multirotor's airframe (``codegen/airframes/NAME.toml``), else ``None``."""
    @property
    def nx(self) -> int: ...
    @property
    def nu(self) -> int: ...
    @property
    def state_labels(self) -> list[str]: ...
    @property
    def state_units(self) -> list[str]: ...
    @property
    def input_labels(self) -> list[str]: ...
    @property
    def input_units(self) -> list[str]: ...
    @property
    def params(self) -> dict[str, float]:
        """The parameters the model evaluates with, in the model's order (f32: the rounded values)."""
    @property
    def param_units(self) -> dict[str, str]: ...
    def dynamics(self, x: ArrayLike, u: ArrayLike, out: Optional[np.ndarray] = None) -> np.ndarray:
        """``f(x, u)``: shape ``(nx,)``, or ``(N, nx)``.

        ``out``: an array of the result's shape and the model's dtype,
        C-contiguous, writeable, sharing no memory with ``x`` or ``u``; the
        result is written there (no allocation) and ``out`` returned.
        """
    def jacobians(self, x: ArrayLike, u: ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
        """``(A, B)``: shapes ``(nx, nx)``, ``(nx, nu)`` (each with a leading ``N`` for a batch)."""
    def dynamics_and_jacobians(
        self, x: ArrayLike, u: ArrayLike
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(f, A, B)`` in one pass."""
    def step(self, x: ArrayLike, u: ArrayLike, dt: float, out: Optional[np.ndarray] = None) -> np.ndarray:
        """One classical RK4 step of ``dt`` seconds, ``u`` held: ``x_next`` (into ``out`` as ``dynamics``)."""
    def step_and_jacobians(
        self, x: ArrayLike, u: ArrayLike, dt: float
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(x_next, F, G)``: the RK4 step and its exact Jacobians."""
    def check(self, x: ArrayLike, u: ArrayLike) -> None:
        """Raises ``ValueError`` when a point breaks a rule of the model."""
    def hover_trim(self) -> Tuple[np.ndarray, np.ndarray]:
        """A rotor-speed model's hover ``(x, u)`` at the origin, heading 0 (the state in the model's attitude)."""
