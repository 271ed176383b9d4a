"""A result a notebook states comes from its code: numbers its cells compute are not typed in its Markdown.

The Markdown refers to the printed output ("printed below", "the table above"); a number typed there goes
stale when the code changes. Each check computes the results with the code the notebook runs, formats
them as a reader would quote them, and requires that no Markdown cell of the notebook holds them
(thesis numbers quoted as printed are not results, and are not listed).
"""

import json
import math
import re
from pathlib import Path

import numpy as np

from ccbook.cases import get_case

NOTEBOOKS = Path(__file__).parent.parent / "notebooks"


def _markdown(stem: str) -> str:
    nb = json.loads((NOTEBOOKS / f"{stem}.ipynb").read_text())
    return "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")


def _typed(text: str, numbers) -> list[str]:
    """The numbers (as text) that ``text`` holds as whole numbers (not as part of a longer one)."""
    return [n for n in numbers if re.search(rf"(?<![\d.]){re.escape(n)}(?![\d])", text)]


def test_the_check_can_fail():
    assert _typed("ρ reaches 244.7 > 188.4", ["244.7"]) == ["244.7"]
    assert _typed("section 6.4; 1244.71 N", ["244.7", "6.4"]) == ["6.4"]


def test_chapter_6_results_are_printed_not_typed():
    from ccbook.cases.omr._printed import printed_rows
    from ccbook.thesis import ch6

    case = get_case("omr")
    p = case.parse({})
    design = case.design(p)
    coriolis = [
        case.group_data(case.parse({"coriolis": form}), "xy")["w_bar"] - p["w_bar_xy"]
        for form in ("eq90", "eq91")
    ]
    rho = case.design(case.parse({"alpha_xy": 60.0})).checks["xy: (20)"].value
    levels = [r["z0_level"] for r in printed_rows(case, p) if r["form"] == "thesis"]
    kz0 = [
        abs(float((ch6.PRINTED[g]["K"] @ np.array(ch6.Z0[a]))[0]))
        for g, a in (("xy", "x"), ("theta", "theta"))
    ]
    delta_xy = design.scalars["delta_xy"]  # (δ_θ rounds to 55, which the text has as the damping c_xy ≈ 55)
    rise_ms = 1e3 * math.log(9) / p["ref_omega"]
    numbers = [f"{v:.1f}" for v in (*coriolis, rho, *kz0)] + [f"{v:.2f}" for v in levels]
    numbers += [f"{v:.0f}" for v in (delta_xy, rise_ms)]
    assert len(set(numbers)) == len(numbers) == 9
    assert _typed(_markdown("06_omr"), numbers) == []


def test_chapter_3_and_7_results_are_printed_not_typed():
    from ccbook.methods.ism._lemma11 import a_max
    from ccbook.sim._unicycle import Lemniscate
    from ccbook.sim._unicycle_lpv import umr_lpv
    from ccbook.thesis import ch7

    case = get_case("pendulum")
    A = case.plant(case.parse({})).linearization()[0]
    frequency = float(np.abs(np.linalg.eigvals(A).imag).max())  # the hanging pendulum's ±2.634j
    bounds = Lemniscate(0.15).bounds()
    tau2 = 0.7 - bounds["v_max"]  # the valid budget τ̄₂ = v_max − v̄_d
    printed_norm = max(np.linalg.norm(Aj, 2) for Aj in ch7.A_VERTICES)
    derived = a_max(umr_lpv((bounds["v_min"], bounds["v_max"]), 3.0, 0.8))
    assert _typed(_markdown("03_ism_linear"), [f"{frequency:.3f}"]) == []
    assert _typed(_markdown("07_umr_tracking"), [f"{tau2:.3f}", f"{printed_norm:.1f}"]) == []
    assert math.isclose(derived, 5.4)  # (1 + d_max)·ω_max: what (117) prints, quoted as printed
