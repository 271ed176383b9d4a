"""Your own plant: the chapter 2, 3 and 5 cases with plant data the thesis does not have.

``from_matrices(method, A=..., B=..., ...)`` returns an instance of the thesis's own case class for
the method, with the plant data replaced and the parameter defaults taken from the arguments:

- ``"saturation"`` (chapter 2, :class:`~ccbook.cases.saturation_demo._case.SaturationDemo`):
  ẋ = Ax + Bσ(u), u = σ(Kx), the largest invariant ellipsoid in the box through x(0);
- ``"ism"`` (chapter 3, Theorem 1, :class:`~ccbook.cases.pendulum._case.PendulumCase`): regulation of
  y = Cx to r with the integral state ẋ_r = r − y, the disturbance w entering through D (default
  B: matched), no parametric uncertainty (δ̄ = 0) and no linearisation error;
- ``"sampled"`` (chapter 5, Lemma 7 → 8 → 9, :class:`~ccbook.cases.et_example._case.EtExample`): the
  linear plant is the single vertex of the LPV description (exact on every box), A0 of Assumption 6
  is the Metzler part of A (the diagonal and the positive off-diagonal entries); n = 2.

The simulated plant is linear (:class:`~ccbook.sim.plants.LinearPlant`) unless ``rhs(t, x, u, w)``
is given; the design always uses the matrices, so a non-linear ``rhs`` is what ``falsify`` then tests
(it is called once per run and step there, at t = 0: time-invariant right-hand sides only).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, NamedTuple

import numpy as np

from ccbook._validation import as_matrix, as_nonnegative, as_positive, as_square, as_vector
from ccbook.cases._base import Case
from ccbook.cases.custom._case import CustomIsm, CustomSampled, CustomSaturation, Vertex, case_params
from ccbook.cases.et_example._case import EtExample
from ccbook.cases.pendulum._case import PendulumCase
from ccbook.cases.saturation_demo._case import SaturationDemo
from ccbook.errors import InvalidInput, describe
from ccbook.methods.sampled._box_data import ChainPlant
from ccbook.sim.plants import require_controllable

__all__ = ["from_matrices", "METHODS"]

METHODS = ("saturation", "ism", "sampled")


class _Plant(NamedTuple):
    """The checked plant data a method's case is built from (D: None for ``"saturation"``)."""

    A: np.ndarray
    B: np.ndarray
    D: np.ndarray | None
    box: np.ndarray
    x0: np.ndarray
    w_bar: float


#: the parameters each method sets from the plant arguments (x0 and box), never from ``**defaults``
_FROM_PLANT = {"saturation": ("x0", "x_bar"), "ism": ("z0", "x_bar"), "sampled": ("x0", "x_bar", "w_max")}


def _box(box, n: int) -> np.ndarray:
    raw = as_vector("box", box, n, allow_inf=True)
    if np.any(np.isinf(raw)):
        raise InvalidInput(
            "box", box, "must be bounded: every half-width finite (an ellipsoid must fit in it)"
        )
    box = as_vector("box", box, n)
    if np.any(box <= 0):
        raise InvalidInput("box", box, "must have positive half-widths |x_i| ≤ box_i")
    return box


def _check_name(name, defaults: dict, method: str) -> None:
    """A case name is text (or None), and ``defaults`` holds no parameter set from the plant."""
    if name is not None and not (isinstance(name, str) and name.strip()):
        raise InvalidInput("name", name, "must be a non-empty text, or None for custom-<method>")
    for key in _FROM_PLANT[method]:
        if key in defaults:
            source = "box" if key == "x_bar" else ("w_bar" if key == "w_max" else "x0")
            raise InvalidInput(
                key, defaults[key], f"is set from the argument {source} for method {method!r}: pass {source}"
            )


def _check_rhs(rhs, x0: np.ndarray, p: int, q: int) -> None:
    """``rhs(0, x0, 0, 0)`` returns n finite numbers, called once as the simulations will call it."""
    if rhs is None:
        return
    if not callable(rhs):
        raise InvalidInput("rhs", rhs, "must be a callable rhs(t, x, u, w) -> dx, or None")
    try:
        dx = rhs(0.0, tuple(x0.tolist()), (0.0,) * p, (0.0,) * q)
    except Exception as exc:  # the reader's function: any failure of it is bad input
        raise InvalidInput(
            "rhs", rhs, f"failed at rhs(0, x0, u=0, w=0) with {type(exc).__name__}: {exc}"
        ) from None
    allowed = f"must return dx, {x0.size} finite numbers (it returned {describe(dx)} at t = 0, x0, u = w = 0)"
    try:
        size = as_vector("rhs", dx).size
    except InvalidInput:
        raise InvalidInput("rhs", rhs, allowed) from None
    if size != x0.size:
        raise InvalidInput("rhs", rhs, allowed)


def _one_column(name: str, M, method: str) -> np.ndarray:
    if M.shape[1] != 1:
        raise InvalidInput(name, M, f"method {method!r} needs one column (one input / one disturbance)")
    return M


def from_matrices(  # noqa: PLR0913 (public keyword API)
    method: str,
    *,
    A,
    B,
    box,
    u_max,
    C=None,
    D=None,
    w_bar=0.0,
    x0=None,
    r=0.0,
    xr_bar=None,
    rhs=None,
    name: str | None = None,
    **defaults: Any,
) -> Case:
    """A case of the chapter 2, 3 or 5 method on the plant ẋ = Ax + Bσ(u) (+ Dw).

    Parameters
    ----------
    method : {"saturation", "ism", "sampled"}
        Chapter 2 (section 2.3), chapter 3 (Theorem 1) or chapter 5 (Lemmas 7–9).
    A : array_like, shape (n, n)
    B : array_like, shape (n, p)
        (A, B) must be controllable; p = 1 for ``"ism"`` and ``"sampled"``.
    box : array_like, shape (n,)
        State constraints |x_i| ≤ box_i (finite, positive).
    u_max : float
        Actuator limit |u| ≤ u_max (> 0).
    C : array_like, shape (1, n)
        Output y = Cx regulated to ``r`` (``"ism"`` only, required there).
    D : array_like, shape (n, 1), optional
        Where w enters (``"ism"``, ``"sampled"``; default B, i.e. matched).
    w_bar : float
        Disturbance bound |w| ≤ w̄ (≥ 0; 0 for ``"saturation"``, which has no disturbance).
    x0 : array_like, shape (n,), optional
        Initial state (default: a quarter of the box along x1).
    r : float
        Reference of y (``"ism"``).
    xr_bar : float, optional
        Bound |x_r| ≤ x̄_r of the integral state (``"ism"``; default the output's bound |C| box).
    rhs : callable, optional
        ``rhs(t, x, u, w) -> dx`` simulated instead of the linear plant (u already saturated).
    name : str, optional
        Case name (default ``custom-<method>``).
    **defaults
        Defaults of any other parameter of the method's case (e.g. ``h_min=0.02``, ``t_final=5.0``).

    Returns
    -------
    Case

    Raises
    ------
    InvalidInput
        Naming the argument, its value and what is allowed.

    Examples
    --------
    >>> from ccbook import from_matrices
    >>> case = from_matrices("saturation", A=[[0, 1], [0, -1]], B=[[0], [1]], box=[2, 2], u_max=1)
    >>> setting = case.parse()
    >>> case.name, case.design(setting).certified
    ('custom-saturation', True)
    """
    if not isinstance(method, str) or method not in METHODS:
        raise InvalidInput("method", method, "must be one of " + ", ".join(METHODS))
    _check_name(name, defaults, method)
    A = as_square("A", A)
    n = A.shape[0]
    B = as_matrix("B", B, (n, None))
    if B.shape[1] == 0:
        raise InvalidInput("B", B, f"must have at least one column (one input), has shape {B.shape}")
    box, u_max, w_bar = _box(box, n), as_positive("u_max", u_max), as_nonnegative("w_bar", w_bar)
    require_controllable(A, B, "(A, B)")
    x0 = np.eye(n)[0] * 0.25 * box[0] if x0 is None else as_vector("x0", x0, n)
    _check_rhs(rhs, x0, B.shape[1], 0 if method == "saturation" else 1)
    values = {"u_max": u_max, **defaults}
    if method == "saturation":
        case = _saturation(_Plant(A, B, None, box, x0, w_bar), values)
    else:
        B = _one_column("B", B, method)
        D = B.copy() if D is None else _one_column("D", as_matrix("D", D, (n, None)), method)
        plant = _Plant(A, B, D, box, x0, w_bar)
        case = _ism(plant, values, C=C, r=r, xr_bar=xr_bar) if method == "ism" else _sampled(plant, values)
    case.rhs, case.name = rhs, name or f"custom-{method}"
    if method == "sampled":
        case.chain_plant = replace(case.chain_plant, name=case.name)
    for key in defaults:
        case.param(key)
    case.parse()
    return case


def _saturation(plant: _Plant, values: dict) -> CustomSaturation:
    if plant.w_bar != 0.0:
        raise InvalidInput("w_bar", plant.w_bar, "method 'saturation' has no disturbance: must be 0")
    case = CustomSaturation()
    values.update(x0=tuple(plant.x0), x_bar=tuple(plant.box))
    case.params = case_params(SaturationDemo.params, values)
    case.A, case.B = plant.A, plant.B
    return case


def _ism(plant: _Plant, values: dict, *, C, r, xr_bar) -> CustomIsm:
    A, B, D, box, x0, w_bar = plant
    if C is None:
        raise InvalidInput("C", C, "method 'ism' needs the output matrix C, shape (1, n)")
    C = as_matrix("C", C, (1, A.shape[0]))
    y_bar = float(np.abs(C[0]) @ box)
    case = CustomIsm()
    values.setdefault("gamma", 5.0)
    values.setdefault("w_amp", 0.5 * w_bar)
    values.setdefault("w_bias", 0.5 * w_bar)
    values.update(w_bar=w_bar, r=float(r))
    values.update(z0=(*x0, 0.0), x_bar=(*box, y_bar if xr_bar is None else as_positive("xr_bar", xr_bar)))
    drop = ("delta_p", "form", "D")
    case.params = case_params(PendulumCase.params, values, drop)
    rp = case.param("r")
    case.params = tuple(
        replace(p, slider=(-0.6 * y_bar, 0.6 * y_bar, y_bar / 100)) if p is rp else p for p in case.params
    )
    if w_bar == 0.0:
        case.params = tuple(
            replace(p, slider=(0.0, 0.5 * values["u_max"], values["u_max"] / 100)) if p.name == "w_bar" else p
            for p in case.params
        )
    case.A, case.B, case.C, case.D = A, B, C, D
    u_lo, u_hi, _ = case.param("u_max").slider
    w_lo, w_hi, _ = case.param("w_bar").slider
    case.explore_map = {
        "x": "u_max",
        "x_values": tuple(float(v) for v in np.linspace(u_lo, u_hi, 7)),
        "y": "w_bar",
        "y_values": tuple(float(v) for v in np.linspace(w_lo, w_hi, 7)),
    }
    return case


def _sampled(plant: _Plant, values: dict) -> CustomSampled:
    A, B, D, box, x0, w_bar = plant
    if A.shape[0] != 2:
        raise InvalidInput(
            "A", A, "method 'sampled' needs n = 2 (the threshold set is computed in the plane)"
        )
    A0 = np.where(np.eye(2, dtype=bool) | (A > 0), A, 0.0)
    require_controllable(A0, B, "(A0, B)")
    if w_bar <= 0.0:
        raise InvalidInput(
            "w_bar", w_bar, "method 'sampled' needs w_bar > 0 (the S-procedure of Lemma 7 divides by it)"
        )
    case = CustomSampled()
    values.update(w_max=w_bar, x0=tuple(x0), x_bar=tuple(box))
    case.params = case_params(EtExample.params, values, ("form", "shift"))
    case.A = A
    case.chain_plant = ChainPlant(A0, B, D, Vertex(A), 1, "custom-sampled")
    return case
