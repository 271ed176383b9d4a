"""What a plant gives Theorem 3's chain (:mod:`ccbook.methods.sampled._theorem3`): its data and options.

The plant-specific part of the chain is data: :class:`Theorem3Data` (one setting, derived before the
first LMI, with the plant's own hypotheses ``certify`` returning a :class:`Certificate`) and
:class:`ChainOptions` (how the chain runs for that plant). :mod:`ccbook.methods.sampled._box_data` makes
them for a plant on a state box (section 5.4, your own), :mod:`ccbook.methods.sampled._tracking_data` for
the unicycle's error dynamics (119).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from ccbook.core._lpv import PolytopicModel
from ccbook.lmi._record import Check

__all__ = ["Certificate", "ChainOptions", "Theorem3Data"]


class Certificate(NamedTuple):
    """What a plant's ``certify`` adds to the chain's design and result.

    Its checks (after the lemmas', in this order), scalars and matrices (after the chain's), and pieces of
    the chain's result (e.g. the points of a drawing).
    """

    checks: Mapping[str, Check]
    scalars: Mapping[str, float]
    matrices: Mapping[str, np.ndarray]
    pieces: Mapping[str, Any]


@dataclass(frozen=True)
class Theorem3Data:
    """One setting of a plant as the chain needs it: everything derived before the first LMI.

    Attributes
    ----------
    name, form : str
        The design's name (the case) and the LMI form this setting is for.
    vertices : array_like, shape (N, n, n)
        Lemma 7's and 8's matrices: A0 + A_j (valid), or [A0 + A_max I] (printed).
    model : PolytopicModel
        The LPV description on Lemma 7's box; the valid ε is taken at its vertices.
    around : callable
        X2 ↦ the LPV description on the box around ℰ(P) = ℰ(X2⁻¹): Lemma 9's vertices (valid form) and
        the exact check's.
    box, x0 : ndarray (n,)
        Lemma 7's box and the initial state.
    u_max, limits : float or ndarray (p,)
        Lemma 7's input limits (70b), and those of the applied law (Lemma 9's |K2 x| bound, the hold's ε).
    w_max, lemma7_w_max : float
        |w| ≤ w_max in Lemmas 8, 9 and ε, and in Lemma 7 (whose disturbance channel may be wider).
    params : mapping
        The setting the design records.
    certify : callable
        The chain's pieces (a dict: ``lemma7``, ``lemma8``, ``lemma9``, ``check``, ``radius``,
        ``epsilon``, ``x0_threshold_level``, ``model_P``, ``solver``) ↦ :class:`Certificate`.
    replaces : tuple of str
        Lemma 7's checks that the plant's certificate replaces.
    """

    name: str
    form: str
    vertices: Any
    model: PolytopicModel
    around: Callable[[np.ndarray], PolytopicModel]
    box: np.ndarray
    x0: Any
    u_max: Any
    limits: Any
    w_max: float
    lemma7_w_max: float
    params: Mapping[str, Any]
    certify: Callable[[dict], Certificate]
    replaces: tuple[str, ...] = field(default=())


@dataclass(frozen=True)
class ChainOptions:
    """How the chain runs: Lemmas 8 and 9 side by side, Lemma 9's search, Lemma 8 solved scaled.

    ``search`` is Lemma 9's ``split``: ``"margin"`` (the bracket [h_min, h_max]) or ``"grid"`` (the fixed
    grid h_min + k·tol, cold or warm from a ``start``, :mod:`ccbook.methods.sampled._algorithm52`);
    ``scaled_lemma8`` solves (72) at R/λ_max(R) (:mod:`ccbook.methods.sampled._lemma8`).
    """

    parallel: bool = False
    search: str = "margin"
    scaled_lemma8: bool = False
