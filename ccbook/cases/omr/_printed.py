"""The printed designs of section 6.4 judged by the LMIs (23) and the set facts of Theorem 1.

For each axis group (``xy``, ``theta``) and each form of (23a) (``thesis``: the printed (X1, −X2)
column; ``valid``: the (γX1, −γX2) column the proof needs), the printed R, P, K, γ = 100, δ are
re-checked with numpy; only the unprinted Z of (23b) is searched for (the best margin it allows).
The thesis gives no bound δ̄ for the uncertainty, so the check uses δ̄ = 0, the choice most
favourable to the printed numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ccbook.lmi._record import Design
from ccbook.thesis import ch6

__all__ = ["printed_check", "printed_rows", "decay_bound"]


def printed_check(case, setting: Mapping[str, Any], group: str, *, form: str) -> dict[str, Any]:
    """Margins of (23) and set checks for the printed numbers of one group, in one form.

    Returns
    -------
    dict
        ``margins`` (name → Margin, z(0) ∈ ℰ(R) included), ``checks`` (name → Check of
        :meth:`AemProblem.checks`), ``lmis_pass`` and ``all_pass`` (bools), ``z0_level``.
    """
    printed, data = ch6.PRINTED[group], ch6.DESIGN[group]
    setting = case.parse(setting)
    aem = case.designer(setting, group, form).aem
    X1, X2 = np.linalg.inv(printed["R"]), np.linalg.inv(printed["P"])
    d = case.group_data(setting, group)
    margins, _ = aem.check_printed(
        X1,
        X2,
        printed["K"] @ X1,
        delta=printed["delta"],
        u0max=data["tau_Lmax"],
        gamma=printed["gamma"],
        r=d["r"],
        dbar=0.0,
        z0=d["z0"],
    )
    record = Design(
        "printed",
        form,
        {"R": printed["R"], "P": printed["P"], "K": printed["K"], "u0max": [data["tau_Lmax"]]},
    )
    checks = aem.checks(record, d["r"], d["z0"])
    lmis_pass = all(m.passed for m in margins.values())
    return {
        "margins": margins,
        "checks": checks,
        "lmis_pass": lmis_pass,
        "all_pass": lmis_pass and all(c.passed for c in checks.values()),
        "z0_level": checks["x0_in_safe_set"].value,
    }


def printed_rows(case, setting: Mapping[str, Any] | None = None) -> list[dict[str, Any]]:
    """One row per (group, form): the largest eigenvalue of (23a), the failed items, z(0)ᵀRz(0)."""
    rows = []
    for group in ("xy", "theta"):
        for form in ("thesis", "valid"):
            out = printed_check(case, setting or {}, group, form=form)
            failed = [m.name for m in out["margins"].values() if not m.passed]
            failed += [c.name for c in out["checks"].values() if not c.passed]
            rows.append(
                {
                    "group": group,
                    "form": form,
                    "max_eig_23a": out["margins"]["(23a)"].max_eig,
                    "failed": failed,
                    "z0_level": out["z0_level"],
                    "all_pass": out["all_pass"],
                }
            )
    return rows


def decay_bound(case, setting: Mapping[str, Any], group: str, gamma: float) -> dict[str, Any]:
    """A necessary condition of the valid (23) with z(0) ∈ ℰ(R): 3μ² < b·u0max/|q(0)|, μ = γr̄²/2.

    When it fails, no valid design of the group exists at this γ (a proof, not a solver's verdict).

    Parameters
    ----------
    case : OmrCase
    setting : mapping
        The case's setting (its u0max = τ_max − τ_Imax, r̄ and z(0) are used).
    group : {"xy", "theta"}
    gamma : float
        γ of (23a), > 0.

    Returns
    -------
    dict
        ``mu`` = γr̄²/2, ``needed`` = 3μ², ``available`` = b·u0max/|q(0)| (b = B̄₂), and ``excluded``
        (True when needed ≥ available: no valid design).

    Notes
    -----
    With Z = G0 X1, the Schur complements of the valid (23a) on the δ block and on −γX2 leave at least
    He((Ā + B̄G0)X1) + γX1PX1 ≺ 0, because for every v the δ terms give
    (B̄ᵀv)²δ/2 + ((Z − Y)v)²/(2δ) ≥ |B̄ᵀv|·|(Z − Y)v|. (23d) gives P ⪰ r̄²R, so Ā + B̄G0 + μI is Hurwitz.
    For the extended subsystem (93)–(94), det(sI − Ā − B̄G0) = s³ + (c − bg2)s² − bg1 s + bg3, and with
    every root λ_i left of −μ the s-coefficient Σ_{i<j} λ_iλ_j = 3μ² − 2μΣν_i + e2(ν) (ν_i = λ_i + μ, a
    Hurwitz set: Σν_i < 0 < e2(ν)) exceeds 3μ². So −bg1 > 3μ². (23b) and z(0) ∈ ℰ(R) give
    |G0 z(0)| ≤ u0max, and z(0) = (q(0), 0, 0), so |g1| ≤ u0max/|q(0)|.
    """
    setting = case.parse(setting)
    designer, data = case.designer(setting, group, "valid"), case.group_data(setting, group)
    mu = float(gamma) * data["r"] ** 2 / 2
    available = float(designer.Bbar[1, 0]) * (data["u_max"] - data["u_Imax"]) / abs(data["z0"][0])
    return {"mu": mu, "needed": 3 * mu**2, "available": available, "excluded": 3 * mu**2 >= available}
