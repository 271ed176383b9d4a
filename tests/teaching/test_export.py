"""Reading without a kernel: python -m ccbook html executes notebooks and writes static HTML."""

import json
from pathlib import Path

from ccbook.cli import main
from ccbook.teaching._export import WIDGET_VIEW

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"


def test_html_export_replaces_the_panel_by_its_picture(tmp_path):
    out = tmp_path / "site"
    assert main(["html", "--out", str(out), "00_start_here.ipynb"]) == 0
    page = (out / "00_start_here.html").read_text()
    assert "ccbook-snapshot" in page and "data:image/png;base64," in page
    assert WIDGET_VIEW not in page
    index = (out / "index.html").read_text()
    assert "00_start_here.html" in index and "FAILED" not in index
    report = json.loads((out / "index.json").read_text())
    assert report["00_start_here.ipynb"]["panels"] >= 1 and report["00_start_here.ipynb"]["error"] is None


def test_html_export_reports_a_failing_notebook(tmp_path):
    import nbformat

    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_markdown_cell("# Broken"), nbformat.v4.new_code_cell("1/0")]
    )
    folder = tmp_path / "nbs"
    folder.mkdir()
    nbformat.write(nb, folder / "broken.ipynb")
    code = main(["html", "--out", str(tmp_path / "o"), "--notebooks", str(folder)])
    assert code == 3
    assert "FAILED: CellExecutionError" in (tmp_path / "o" / "index.html").read_text()


def test_html_out_must_be_a_folder(tmp_path):
    target = tmp_path / "file.txt"
    target.write_text("x")
    assert main(["html", "--out", str(target), "00_start_here.ipynb"]) == 2
    assert main(["html", "--out", "", "00_start_here.ipynb"]) == 2
    assert main(["html", "--out", str(tmp_path / "o"), "nope.ipynb"]) == 2
