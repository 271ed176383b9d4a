"""The thesis's figures: number → caption, and which of them are results the workbook reproduces.

Captions are as printed. Four figures have no caption in the text (only an image): their captions
here are read off the sentence that cites them and marked as inferred.
"""

from __future__ import annotations

__all__ = ["CAPTIONS", "INFERRED", "DIAGRAMS", "RESULT_FIGURES", "chapter_of"]

CAPTIONS = {
    3: "Barrier Lyapunov Function",
    5: "State x_1 and its constraints",
    6: "State x₂ and its constraints",
    7: "State x_r",
    8: "Regulation errors",
    9: "Control signals u_0, u_I and u for the discontinuous ISMC",
    10: "Control signals u_0, u_I and u for the continuous ISMC",
    11: "Control signal u_0 for the linear control",
    12: "State trajectories and ellipsoid ℰ(R)",
    13: "States trajectories, state constraints projection, ellipsoids ℰ(R_p), ℰ(P_r,p), and polytope 𝒫_x",
    15: "System trajectories in open-loop and state constraints",
    16: "System trajectories and state constraints for h = 0.2",
    17: "Phase portrait",
    18: "Control signals",
    20: "System trajectories and state constraints",
    21: "Control signals",
    22: "Phase portrait",
    23: "State trajectories, ellipsoids, and state constraints for x",
    24: "State trajectories, ellipsoids, and state constraints for θ",
    25: "Control signals τ_1L, τ_1I and τ_1 for system x",
    26: "Control signals τ_3L, τ_3I and τ_3 for system θ",
    27: "Phase portrait x - y",
    28: "State trajectory for x",
    29: "State trajectory for y",
    30: "State trajectory for θ",
    33: "System Trajectories (Lemniscate Curve)",
    34: "System Trajectories (Lemniscate Curve)",
    35: "Control Signals (Lemniscate Curve)",
    36: "Tracking Error and Ellipsoids (Lemniscate Curve)",
    37: "Tracking Error Norm, e_x = x_d − x, e_y = y_d − y (Lemniscate Curve)",
    38: "System Trajectories (Sine Curve)",
    39: "Control Signals (Sine Curve)",
    40: "Tracking Error and Ellipsoids (Sine Curve)",
    41: "Tracking Error Norm, e_x = x_d − x, e_y = y_d − y (Sine Curve)",
    42: "System Trajectories",
    43: "System Trajectories",
    44: "Control Signals",
    45: "Tracking Error and Ellipsoids",
    46: "Tracking Error Norm, e_x = x_d − x, e_y = y_d − y",
}

#: figures printed without a caption; the caption above is read off the text that cites them
INFERRED = frozenset({20, 29, 39, 40})

#: block diagrams, drawn as Mermaid diagrams in the notebooks (not result figures)
DIAGRAMS = {
    4: "Closed-loop diagram (chapter 3)",
    14: "Closed-loop diagram (chapter 4)",
    19: "Closed-loop diagram (chapter 5)",
}

#: the thesis's result figures (not photographs, schematics or block diagrams)
RESULT_FIGURES = tuple(sorted(CAPTIONS))

_CHAPTERS = ((3, 2), (13, 3), (18, 4), (22, 5), (30, 6), (41, 7), (46, 8))


def chapter_of(number: int) -> int:
    """The thesis chapter a figure number belongs to (Figures 3 → 2, 5-13 → 3, ..., 42-46 → 8)."""
    for last, chapter in _CHAPTERS:
        if number <= last:
            return chapter
    raise ValueError(f"the thesis has no Figure {number}")
