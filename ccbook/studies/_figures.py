"""Every figure of the workbook without Jupyter: PNG files ``chCC_figNN_*.png`` after the thesis's numbers.

Each case's :meth:`~ccbook.cases.Case.figures` returns name → figure; a name ``figNN_...`` is the
counterpart of the thesis's Figure NN, any other name is a figure of the workbook's own (a feasibility
boundary, an update count, ...). :func:`write_figures` saves them into one folder and writes
``index.md``: file, thesis figure, the thesis's caption (:mod:`ccbook.thesis._figures`) and the case.
"""

from __future__ import annotations

import re
from pathlib import Path

from ccbook.cases import cases_of_chapter, get_case
from ccbook.thesis._figures import CAPTIONS, INFERRED, RESULT_FIGURES
from ccbook.views.plotting import book_style

__all__ = ["write_figures", "thesis_number", "figure_problems"]

_NUMBER = re.compile(r"^fig(\d+)")


def thesis_number(name: str) -> int | None:
    """The thesis figure a figure name stands for (``"fig08_error"`` → 8), or None for workbook extras."""
    match = _NUMBER.match(name)
    return int(match.group(1)) if match else None


def figure_problems(fig) -> list[str]:
    """What a reader would miss in a figure: an axis without a label, several labelled lines without a legend.

    A legend anywhere in the figure serves every axes (stacked axes repeat the same lines).

    An axis shared with a labelled one, or whose tick labels are hidden, may go unlabelled (stacked axes
    write the label once); colour bars are not checked.

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    list of str
        One entry per problem (empty when the figure can be read).
    """
    problems, most = [], 0
    bars = {ax for ax in fig.axes if ax.get_label() == "<colorbar>"}
    for k, ax in enumerate(fig.axes):
        if ax in bars or not ax.get_visible():
            continue
        for name in ("x", "y"):
            if not _labelled(ax, name):
                problems.append(f"axes {k}: no {name} label")
        named = {
            a.get_label() for a in (*ax.get_lines(), *ax.collections) if not a.get_label().startswith("_")
        }
        most = max(most, len(named))
    legends = fig.legends or [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    if most > 1 and not legends:
        problems.append(f"{most} labelled lines in one axes and no legend")
    return problems


def _labelled(ax, name: str) -> bool:
    """The axis has a label, or its tick labels are hidden, or an axes sharing it has one (written once)."""
    axis, side = (ax.xaxis, "labelbottom") if name == "x" else (ax.yaxis, "labelleft")
    if axis.get_label_text().strip() or axis.get_tick_params(which="major").get(side) is False:
        return True
    shared = (ax.get_shared_x_axes() if name == "x" else ax.get_shared_y_axes()).get_siblings(ax)
    return any((o.xaxis if name == "x" else o.yaxis).get_label_text().strip() for o in shared)


def write_figures(chapters: list[int], out: Path, *, dpi: int = 120, progress: bool = True) -> list[dict]:
    """Draw every figure of the cases of ``chapters`` into ``out`` and write ``out/index.md``.

    Parameters
    ----------
    chapters : list of int
    out : Path
        An existing folder; every file is written inside it.
    dpi : int
    progress : bool
        A progress bar over the cases (tqdm).

    Returns
    -------
    list of dict
        One row per file: ``file``, ``figure`` (thesis number or None), ``caption``, ``case``, ``chapter``.
    """
    from tqdm.auto import tqdm

    names = [(chapter, name) for chapter in chapters for name in cases_of_chapter(chapter)]
    rows = []
    for chapter, name in tqdm(names, desc="figures", disable=not progress):
        with book_style():
            for key, fig in get_case(name).figures().items():
                number = thesis_number(key)
                file = f"ch{chapter:02d}_{key}.png"
                fig.savefig(out / file, dpi=dpi, bbox_inches="tight")
                caption = CAPTIONS.get(number, "") if number is not None else _extra_caption(fig, key)
                if number in INFERRED:
                    caption += " (caption inferred from the text)"
                rows.append(
                    {"file": file, "figure": number, "caption": caption, "case": name, "chapter": chapter}
                )
    rows.sort(key=lambda r: (r["chapter"], r["figure"] is None, r["figure"] or 0, r["file"]))
    (out / "index.md").write_text(_index(rows), encoding="utf-8")
    return rows


def _extra_caption(fig, key: str) -> str:
    title = fig._suptitle.get_text() if fig._suptitle is not None else ""
    if not title and fig.axes:
        title = fig.axes[0].get_title()
    return f"workbook figure: {title or key.replace('_', ' ')}"


def _index(rows: list[dict]) -> str:
    done = {r["figure"] for r in rows if r["figure"] is not None}
    missing = [n for n in RESULT_FIGURES if n not in done]
    lines = [
        "# ccbook figures",
        "",
        "Counterparts of the thesis's result figures (named after its figure numbers) and the workbook's",
        "own figures.",
        "",
        "| file | thesis figure | caption | case |",
        "|---|---|---|---|",
    ]
    for r in rows:
        number = f"Figure {r['figure']}" if r["figure"] is not None else "—"
        caption = r["caption"].replace("|", r"\|")
        lines.append(f"| [{r['file']}]({r['file']}) | {number} | {caption} | {r['case']} |")
    if missing:
        lines += [
            "",
            "Result figures without a counterpart in these chapters: " + ", ".join(map(str, missing)) + ".",
        ]
    return "\n".join(lines) + "\n"
