"""Which cvxpy solvers can solve ccbook's LMIs, the check of a ``solver=`` argument, and their defaults.

An LMI program needs a conic solver with a positive-semidefinite cone (and the exponential cone for
the log-det objectives); of those installed, cvxpy's registry says which. A name that is unknown, not
installed or unable to solve an SDP is bad input (``InvalidInput``, exit status 2 on the command
line), never an "infeasible" design.

:data:`SOLVER_DEFAULTS` are the options ccbook passes to a solver unless the caller gives its own
(:func:`solver_options`, applied by :meth:`ccbook.lmi._program.LmiProgram.solve`): a read-only constant,
nothing is set in cvxpy or in the solver at import.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from types import MappingProxyType
from typing import Any

import numpy as np

from ccbook.errors import InvalidInput

__all__ = [
    "usable_solvers",
    "check_solver",
    "check_design_solver",
    "CERTIFYING_SOLVERS",
    "set_parameter",
    "solver_options",
    "SOLVER_DEFAULTS",
    "SCALE_HINT",
    "DATA_LIMIT",
]

#: largest absolute value of the data fed to a solver (beyond it the LMIs are ill-scaled)
DATA_LIMIT = 1e12
SCALE_HINT = "the parameters are too large or too small for double precision (see 'Limits and errors')"

#: Solver options used unless the caller passes its own (solver name → options, both read-only).
#: Clarabel, ``max_threads=1``: ccbook's LMIs are small (KKT systems of a few hundred rows, PSD blocks of
#: at most ~14×14), for which Clarabel's threads cost more than they save (on two cores a 14×14
#: Lemma 9 solve takes ~52 ms with one thread, 85–140 ms with its default; ``python -m ccbook bench``).
SOLVER_DEFAULTS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {"CLARABEL": MappingProxyType({"max_threads": 1})}
)


#: The solvers whose points pass the numpy re-check of a case's design: interior-point solvers. SCS (a
#: first-order method) solves LMI programs, but its points miss the strict margins of the re-check on
#: most cases even at eps_abs = eps_rel = 1e-9 and 10⁵ iterations (saturation-demo passes; pendulum,
#: omr and the unicycle cases end "optimal_inaccurate"; et-example fails its hypotheses): a case's
#: design refuses it rather than report "infeasible" for a design that exists.
CERTIFYING_SOLVERS = ("CLARABEL",)


@cache
def usable_solvers() -> tuple[str, ...]:
    """The installed solvers that can solve an LMI program (a PSD and an exponential cone).

    Examples
    --------
    >>> "CLARABEL" in usable_solvers()
    True
    """
    from cvxpy.constraints import PSD, ExpCone
    from cvxpy.reductions.solvers.defines import INSTALLED_CONIC_SOLVERS, SOLVER_MAP_CONIC

    out = []
    for name in INSTALLED_CONIC_SOLVERS:
        cones = SOLVER_MAP_CONIC[name].SUPPORTED_CONSTRAINTS
        psd = PSD in cones or any(getattr(c, "__name__", "") == "SvecPSD" for c in cones)
        if psd and ExpCone in cones:
            out.append(name)
    return tuple(out)


def check_solver(solver) -> str:
    """``solver`` upper-cased if it is a usable LMI solver; ``InvalidInput`` listing them otherwise."""
    usable = usable_solvers()
    name = solver.upper() if isinstance(solver, str) else solver
    if name not in usable:
        import cvxpy as cp

        why = "is not installed" if name not in cp.installed_solvers() else "cannot solve LMIs (no PSD cone)"
        raise InvalidInput(
            "solver",
            solver,
            f"{why}: must be one of the installed LMI solvers {', '.join(usable)}",
            hint="the default is CLARABEL",
        )
    return name


def check_design_solver(solver) -> str:
    """``solver`` upper-cased if a case's design can be certified with it (:data:`CERTIFYING_SOLVERS`).

    An unknown or unusable name is refused as by :func:`check_solver`; a usable LMI solver that
    cannot certify (SCS) is refused naming the ones that can. :class:`~ccbook.lmi._program.LmiProgram`
    itself takes every usable solver, with the caller's options.

    Examples
    --------
    >>> check_design_solver("clarabel")
    'CLARABEL'
    """
    name = check_solver(solver)
    if name not in CERTIFYING_SOLVERS:
        raise InvalidInput(
            "solver",
            solver,
            "cannot certify a case's design (a first-order solver: its points miss the strict margins "
            f"of the numpy re-check): must be one of {', '.join(CERTIFYING_SOLVERS)}",
            hint="the default is CLARABEL; LmiProgram.solve still takes SCS with your own tolerances",
        )
    return name


def set_parameter(program: str, key: str, par, value: Any, params: Mapping[str, Any] | None = None) -> None:
    """Set the cvxpy Parameter ``par`` of ``program``, refusing data that are not finite or too large.

    ``params`` (the reader's setting) is what the error shows; the Parameter's own name is internal.
    """
    arr = np.asarray(value, dtype=float)
    if arr.size and not np.abs(arr).max() <= DATA_LIMIT:  # also NaN and ±inf
        raise InvalidInput(
            f"{program} data {key}",
            dict(params or {}) or value,
            f"must be finite and at most {DATA_LIMIT:g} in absolute value",
            hint=SCALE_HINT,
        )
    if _admissible(par, value):
        par.save_value(value)
        return
    try:
        par.value = value
    except ValueError as exc:
        raise InvalidInput(
            f"{program} data {key}", value, str(exc).splitlines()[0], hint=SCALE_HINT
        ) from None


#: the attributes of a Parameter under which :func:`_admissible` can decide cvxpy's check
_SIGN_FREE, _NONNEGATIVE = frozenset(), (frozenset({"nonneg"}), frozenset({"pos"}))
_SYMMETRIC = frozenset({"symmetric"})


def _admissible(par, value: Any) -> bool:
    """Whether the check cvxpy makes of ``value`` for ``par`` passes and keeps ``value`` itself.

    That is so for a float64 array of the Parameter's shape (a float for a scalar one) that equals
    its projection on the Parameter's attributes: any value without attributes, a value ≥ 0 for
    ``nonneg`` or ``pos``, a matrix equal to its transpose for ``symmetric`` (finite and at most
    :data:`DATA_LIMIT`, so that (M + Mᵀ)/2 = M exactly). Anything else is left to cvxpy's own check,
    which costs more than most of a small solve.
    """
    if type(value) is np.ndarray:
        if value.dtype != np.float64 or value.shape != par.shape:
            return False
    elif type(value) not in (float, np.float64) or par.shape != ():
        return False
    attributes = frozenset(k for k, v in par.attributes.items() if v is True)
    if attributes == _SIGN_FREE:
        return True
    if attributes == _SYMMETRIC:
        return np.ndim(value) == 2 and bool(np.array_equal(value, value.T))
    return attributes in _NONNEGATIVE and bool(np.all(value >= 0))


def solver_options(solver: str, options: Mapping[str, Any] | None = None) -> dict:
    """The options of one solve: :data:`SOLVER_DEFAULTS` of ``solver``, overridden by ``options``.

    Examples
    --------
    >>> solver_options("CLARABEL")
    {'max_threads': 1}
    >>> solver_options("CLARABEL", {"max_threads": 2, "max_iter": 50})
    {'max_threads': 2, 'max_iter': 50}
    >>> solver_options("SCS")
    {}
    """
    return {**SOLVER_DEFAULTS.get(solver, {}), **(options or {})}
