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

from ccbook.lmi.record import Design
from ccbook.thesis import ch6

__all__ = ["printed_check", "printed_rows"]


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
