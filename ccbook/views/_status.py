"""The Explore panel's status line: one function, :func:`status_html`, and its number formatting.

Four states, each in its own colour: a design that is **certified** (feasible and every hypothesis of
its theorem holds), **solved, not certified** (feasible, naming the failed hypotheses), **infeasible**
(no design; the drawing keeps the last feasible setting) and **invalid input** (a value the case does
not admit); and a fifth, **certifying…**, the first picture of a two-stage panel while the
certificate of its setting is being solved (``ExplorePanel.update``). Numbers are written as numbers
(``u_max = 2``, never ``u_max=[2.]``) with an ASCII minus, and the setting is written with the
parameter names and values the sliders show.
"""

from __future__ import annotations

import html
import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

__all__ = [
    "STATES",
    "LINE_HEIGHT",
    "STATUS_HEIGHT",
    "number",
    "fixed",
    "setting_text",
    "status_html",
    "state_of",
]

#: line height of the status text (em); the panel's status box holds three such lines (``STATUS_HEIGHT``)
LINE_HEIGHT = 1.4
STATUS_HEIGHT = f"{3 * LINE_HEIGHT + 0.2:.1f}em"

#: state → (heading, colour)
STATES = {
    "certified": ("Certified", "#2ca02c"),
    # a two-stage panel's first picture, while its certificate is being solved (ExplorePanel.update)
    "certifying": ("Certifying…", "#1f77b4"),
    "not certified": ("Solved, not certified", "#b8860b"),
    "infeasible": ("Infeasible", "#d62728"),
    "invalid": ("Invalid input", "#7f7f7f"),
}


def number(value: Any, digits: int = 4) -> str:
    """A value as the reader reads it: ``2``, ``0.1734``, ``-0.15``, ``(1, 2)``, ``valid``.

    Examples
    --------
    >>> number(np.array([2.0])), number(-0.15), number(1e-7), number((0.5, 0.0))
    ('2', '-0.15', '1e-07', '(0.5, 0)')
    """
    if isinstance(value, str):
        return value
    if isinstance(value, bool | np.bool_):
        return "true" if value else "false"
    arr = np.asarray(value)
    if arr.dtype.kind in "biuf" and arr.size == 1:
        v = float(arr.reshape(-1)[0])
        if not math.isfinite(v):
            return str(v)
        text = f"{v:.{digits}g}"
        return "0" if text == "-0" else text
    if arr.dtype.kind in "biuf":
        return "(" + ", ".join(number(v, digits) for v in arr.reshape(-1)) + ")"
    return str(value)


def fixed(values, decimals: int = 2) -> str:
    """A vector in fixed point, as the status lines write a gain row: ``(-1.23, 0.05)``.

    Examples
    --------
    >>> fixed(np.array([-1.234, 0.05])), fixed([1.0], 3)
    ('(-1.23, 0.05)', '(1.000)')
    """
    return "(" + ", ".join(f"{v:.{decimals}f}" for v in np.ravel(values)) + ")"


def setting_text(values: Mapping[str, Any], names: Iterable[str] | None = None) -> str:
    """``"u_max = 6, w_bar = 4"`` for the named entries of ``values`` (all of them by default)."""
    keys = list(values) if names is None else [k for k in names if k in values]
    return ", ".join(f"{k} = {number(values[k])}" for k in keys)


def state_of(design) -> str:
    """``"certified"`` or ``"not certified"`` for a solved :class:`~ccbook.lmi._record.Design`."""
    return "certified" if design.certified else "not certified"


def status_html(
    state: str,
    setting: str = "",
    detail: str = "",
    failures: Iterable[str] = (),
    hint: str = "",
    timing: str = "",
) -> str:
    """The status line as HTML.

    Parameters
    ----------
    state : {"certified", "certifying", "not certified", "infeasible", "invalid"}
    setting : str
        The current setting in the sliders' names and values (:func:`setting_text`).
    detail : str
        What the case reports (a feasible design's figures, or why there is no design).
    failures : iterable of str
        The failed hypotheses of a solved, not certified design (``Design.failures()``).
    hint : str
        A computed hint (a neighbouring setting that has a design), or empty.
    timing : str
        E.g. ``"solve 2.1 ms, update 40 ms"``.

    Returns
    -------
    str
        Plain text is escaped; the heading is bold in the state's colour.

    Examples
    --------
    >>> "Solved, not certified" in status_html("not certified", failures=["(77)"])
    True
    """
    if state not in STATES:
        raise ValueError(f"state must be one of {', '.join(STATES)}, got {state!r}")
    heading, colour = STATES[state]
    failed = list(failures)
    if state == "not certified" and failed:
        heading += " (fails " + ", ".join(failed) + ")"
    parts = [f"<b style='color:{colour}'>{html.escape(heading)}</b>"]
    if setting:
        parts.append(("at " if state in ("infeasible", "invalid") else "") + html.escape(setting))
    if detail:
        parts.append(html.escape(detail))
    text = " — ".join(parts[:2]) + ("" if len(parts) < 3 else ". " + ". ".join(parts[2:]))
    if state == "infeasible":
        text += ". The drawing shows the last feasible setting"
    if hint:
        text += f". <i>{html.escape(hint)}</i>"
    if timing:
        text += f" <span style='color:#777'>({html.escape(timing)})</span>"
    return f"<div style='line-height:{LINE_HEIGHT}'>{text}</div>"
