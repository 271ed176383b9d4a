"""Reading without a kernel: every notebook executed and exported to HTML, with an index page.

Each notebook runs top to bottom in a fresh kernel (nbclient, with a per-cell time limit), then
nbconvert writes it as HTML. Live widgets cannot run in a static page, so every widget output is
replaced by the static form the output carries beside it: the Explore panels put a PNG of their
default drawing and their status line there (:meth:`ccbook.views._panel.ExplorePanel.snapshot_html`).
"""

from __future__ import annotations

import html
import json
import time
from pathlib import Path

from ccbook.errors import InvalidInput

__all__ = ["export_html", "WIDGET_VIEW"]

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def _static(nb) -> int:
    """Drop widget views that have a static alternative; returns how many were replaced."""
    replaced = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if WIDGET_VIEW in data and ("text/html" in data or "image/png" in data):
                del data[WIDGET_VIEW]
                replaced += 1
    nb.metadata.pop("widgets", None)
    return replaced


def _title(nb, fallback: str) -> str:
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("#"):
                    return line.lstrip("#").strip()
    return fallback


def export_html(
    notebooks: list[Path], out: Path, *, cell_timeout: int = 300, progress: bool = True
) -> dict[str, dict]:
    """Execute ``notebooks`` and write each as HTML into ``out``, plus ``out/index.html``.

    Parameters
    ----------
    notebooks : list of Path
        The ``.ipynb`` files, run in their own folder (so relative paths resolve as in JupyterLab).
    out : Path
        The folder to write into; created if missing. Nothing is written outside it.
    cell_timeout : int
        Seconds one cell may run before the notebook counts as failed.
    progress : bool
        Show a progress bar (tqdm).

    Returns
    -------
    dict
        Per notebook: ``html`` (file name or None), ``title``, ``seconds``, ``panels`` (widget outputs
        replaced by their static picture) and ``error`` (None or the message).
    """
    import nbformat
    from nbclient import NotebookClient
    from nbconvert import HTMLExporter
    from tqdm.auto import tqdm

    if not notebooks:
        raise InvalidInput("notebooks", notebooks, "needs at least one notebook")
    out.mkdir(parents=True, exist_ok=True)
    exporter = HTMLExporter(template_name="lab")
    report = {}
    for path in tqdm(notebooks, desc="notebooks", disable=not progress):
        nb = nbformat.read(path, as_version=4)
        row = {"html": None, "title": _title(nb, path.stem), "panels": 0, "error": None}
        start = time.perf_counter()
        try:
            NotebookClient(
                nb,
                timeout=cell_timeout,
                kernel_name="python3",
                resources={"metadata": {"path": str(path.parent)}},
            ).execute()
        except Exception as exc:  # a failing notebook is reported in the index, the others still run
            row["error"] = f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
        row["seconds"] = round(time.perf_counter() - start, 1)
        row["panels"] = _static(nb)
        body, _ = exporter.from_notebook_node(nb)
        name = path.stem + ".html"
        (out / name).write_text(body, encoding="utf-8")
        row["html"] = name
        report[path.name] = row
    (out / "index.html").write_text(_index(report), encoding="utf-8")
    (out / "index.json").write_text(json.dumps(report, indent=2, allow_nan=False), encoding="utf-8")
    return report


def _index(report: dict[str, dict]) -> str:
    items = []
    for name, row in report.items():
        state = "ran" if row["error"] is None else f"FAILED: {html.escape(row['error'])}"
        items.append(
            f"<li><a href='{html.escape(row['html'])}'>{html.escape(row['title'])}</a> "
            f"<code>{html.escape(name)}</code> — {state}, {row['seconds']} s</li>"
        )
    return (
        "<!doctype html><meta charset='utf-8'><title>ccbook notebooks</title>"
        "<h1>ccbook: the workbook, executed</h1><p>Static pages: the Explore panels show their default "
        "setting. Open the notebooks in JupyterLab to move the sliders.</p><ol>" + "".join(items) + "</ol>"
    )
