"""The records of a solve and of a design: solver facts, matrices, scalars and certificate checks.

:meth:`LmiProgram.solve` returns a :class:`Solution`; every design object's ``solve`` returns a frozen
:class:`Design`.
Its ``margins`` are the numpy re-check of each named LMI at the returned point; its ``checks`` are
the set-level facts the method's proof needs (x(0) in the safe set, safe set inside the
constraints, ...). ``Design.certified`` is true only when every one of them passes.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

__all__ = ["Margin", "Check", "Design", "Solution"]


@dataclass(frozen=True)
class Margin:
    """The numpy re-check of one LMI, read as G ≺ 0 (or ⪯ 0).

    Attributes
    ----------
    name : str
    max_eig : float
        λ_max(G) at the point (the largest entry for elementwise constraints); negative is good.
    bound : float
        The largest admissible value: −margin/2 for strict LMIs, 0 for non-strict ones.
    passed : bool
    strict : bool
    """

    name: str
    max_eig: float
    bound: float
    passed: bool
    strict: bool

    def __post_init__(self):
        object.__setattr__(self, "max_eig", float(self.max_eig))
        object.__setattr__(self, "passed", bool(self.passed))


@dataclass(frozen=True)
class Check:
    """A set-level certificate fact, e.g. ``x0_in_safe_set``.

    Attributes
    ----------
    name : str
    passed : bool
    value : float or None
        The number behind the verdict (e.g. x0ᵀ R x0, which must be ≤ 1).
    detail : str
        One sentence saying what was tested.
    """

    name: str
    passed: bool
    value: float | None = None
    detail: str = ""

    def __post_init__(self):
        object.__setattr__(self, "passed", bool(self.passed))
        if self.value is not None:
            object.__setattr__(self, "value", float(self.value))


def _frozen_arrays(mats: Mapping[str, Any]) -> Mapping[str, np.ndarray]:
    out = {}
    for key, val in mats.items():
        arr = np.array(val, dtype=float)
        arr.setflags(write=False)
        out[key] = arr
    return MappingProxyType(out)


@dataclass(frozen=True)
class Design:
    """A solved (or printed) design and the evidence that it is a certificate.

    Attributes
    ----------
    name : str
        Method or case name.
    form : str
        ``"valid"`` (the workbook's corrected form) or ``"thesis"`` (the printed form), or a
        method-specific label such as ``"classical"``.
    matrices : mapping of str → ndarray
        At least the safe-set matrix ``R`` and the gains (gains have shape (p, n)).
    scalars : mapping of str → float
    solver : str
        Solver name, or ``"printed"`` for numbers copied from the thesis.
    status : str
    solve_time : float
        Seconds spent in ``Problem.solve``.
    margins : mapping of str → Margin
    checks : mapping of str → Check
    params : mapping of str → object
        The parameter values the design was made with.
    """

    name: str
    form: str
    matrices: Mapping[str, np.ndarray]
    scalars: Mapping[str, float] = field(default_factory=dict)
    solver: str = ""
    status: str = ""
    solve_time: float = 0.0
    margins: Mapping[str, Margin] = field(default_factory=dict)
    checks: Mapping[str, Check] = field(default_factory=dict)
    params: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "matrices", _frozen_arrays(self.matrices))
        object.__setattr__(self, "scalars", MappingProxyType({k: float(v) for k, v in self.scalars.items()}))
        object.__setattr__(self, "margins", MappingProxyType(dict(self.margins)))
        object.__setattr__(self, "checks", MappingProxyType(dict(self.checks)))
        object.__setattr__(self, "params", MappingProxyType(dict(self.params)))

    @property
    def feasible(self) -> bool:
        """The LMIs were solved and every one passed its numpy re-check at the returned point."""
        return bool(self.margins) and all(m.passed for m in self.margins.values())

    @property
    def certified(self) -> bool:
        """Feasible, and every hypothesis of the theorem the design relies on (``checks``) holds."""
        return self.feasible and all(c.passed for c in self.checks.values())

    def hypotheses(self) -> list[dict[str, Any]]:
        """Every hypothesis as ``{name, passed, value, meaning}``: the LMIs first, then the checks.

        Returns
        -------
        list of dict
        """
        rows = [
            {
                "name": f"LMI {m.name}",
                "passed": m.passed,
                "value": m.max_eig,
                "meaning": f"λ_max ≤ {m.bound:.1e}",
            }
            for m in self.margins.values()
        ]
        rows += [
            {"name": c.name, "passed": c.passed, "value": c.value, "meaning": c.detail}
            for c in self.checks.values()
        ]
        return rows

    def failures(self) -> list[str]:
        """Names of the LMIs and checks that did not pass.

        Returns
        -------
        list of str
            Empty when the design is certified.
        """
        bad = [m.name for m in self.margins.values() if not m.passed]
        return bad + [c.name for c in self.checks.values() if not c.passed]

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dictionary in the command line's format (README, "The command line").

        Strict JSON: a value that is not finite (e.g. the margin −inf of an LMI with no solution) is
        ``None``; its ``passed`` says what it means.

        Returns
        -------
        dict
        """
        checks: dict[str, Any] = {"lmi_margins": {k: _number(m.max_eig) for k, m in self.margins.items()}}
        checks["lmi_passed"] = {k: m.passed for k, m in self.margins.items()}
        checks.update({k: c.passed for k, c in self.checks.items()})
        checks["values"] = {k: _number(c.value) for k, c in self.checks.items() if c.value is not None}
        rows = [dict(row, value=_number(row["value"])) for row in self.hypotheses()]
        return {
            "name": self.name,
            "form": self.form,
            "feasible": self.feasible,
            "certified": self.certified,
            "hypotheses": rows,
            "solver": self.solver,
            "status": self.status,
            "solve_ms": 1e3 * self.solve_time,
            "matrices": {k: v.tolist() for k, v in self.matrices.items()},
            "scalars": {k: _number(v) for k, v in self.scalars.items()},
            "checks": checks,
        }


def _number(value):
    """``value`` as a float, or None when it is missing or not finite (strict JSON)."""
    return None if value is None or not np.isfinite(value) else float(value)


@dataclass(frozen=True)
class Solution:
    """What :meth:`LmiProgram.solve` returns: numpy values, status and re-check.

    The objective's value at the point is ``objective``; a re-solve hands it over deferred (a function
    cvxpy evaluates on the first read, :mod:`ccbook.lmi._compiled`), since few callers read it.
    """

    values: Mapping[str, np.ndarray]
    _objective: float | Callable[[], float]
    status: str
    solver: str
    solve_time: float
    margins: Mapping[str, Margin] = field(default_factory=dict)

    @property
    def objective(self) -> float:
        """The objective's value at ``values`` (cvxpy's ``Problem.value`` of the solve)."""
        if callable(self._objective):
            object.__setattr__(self, "_objective", float(self._objective()))
        return self._objective

    def to_design(self, name, form, matrices, *, scalars=None, checks=None, params=None) -> Design:
        """The :class:`Design` of this solution: its solver facts and re-check, with the given content."""
        return Design(
            name,
            form,
            matrices,
            scalars or {},
            self.solver,
            self.status,
            self.solve_time,
            self.margins,
            checks or {},
            params or {},
        )
