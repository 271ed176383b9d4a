"""The appendix helpers: formatting, comparison rows and heading links that must resolve."""

import json

import numpy as np
import pytest

from ccbook.errors import InvalidInput
from ccbook.teaching._appendix import (
    comparison_rows,
    fmt,
    heading_link,
    max_gap,
    missing_anchors,
    notebook_anchors,
)


def test_fmt_shapes_and_digits():
    assert fmt(3.14159, 3) == "3.14"
    assert fmt([1.0, 2.5]) == "[1, 2.5]"
    assert fmt(np.eye(2)) == "[[1, 0], [0, 1]]"
    with pytest.raises(InvalidInput, match="digits"):
        fmt(1.0, 0)
    with pytest.raises(InvalidInput, match="value"):
        fmt(np.zeros((2, 2, 2)))


def test_max_gap_and_rows():
    assert max_gap([[1.0, 2.0]], [[1.5, 1.0]]) == 1.0
    with pytest.raises(InvalidInput, match="computed"):
        max_gap([1.0, 2.0], [1.0])
    rows = comparison_rows([("a", [1.0, 2.0], [1.0, 2.25]), ("b", "as printed", None)])
    assert rows == [("a", "[1, 2]", "[1, 2.25]", "0.25"), ("b", "as printed", "—", "—")]


def test_heading_link_anchor():
    link = heading_link("04_interval_predictor_mpc", "The safe set ℛ (39)–(42)", label="04")
    assert link == "[04](04_interval_predictor_mpc.ipynb#The-safe-set-ℛ-(39)–(42))"
    for bad in ("", "x.ipynb", "a/b"):
        with pytest.raises(InvalidInput, match="notebook"):
            heading_link(bad, "Summary")
    with pytest.raises(InvalidInput, match="heading"):
        heading_link("03_ism_linear", "a | b")


def test_missing_anchors_finds_wrong_headings(tmp_path):
    cells = [
        {"cell_type": "markdown", "source": ["# Title\n", "text\n", "## Thesis beside workbook"]},
        {"cell_type": "code", "source": ["# not a heading"], "outputs": []},
    ]
    (tmp_path / "03_x.ipynb").write_text(json.dumps({"cells": cells}), encoding="utf-8")
    assert notebook_anchors(tmp_path / "03_x.ipynb") == {"Title", "Thesis-beside-workbook"}
    good = heading_link("03_x", "Thesis beside workbook")
    wrong = heading_link("03_x", "not a heading")
    absent = heading_link("09_absent", "Title")
    assert missing_anchors([good, wrong, absent, "no link"], tmp_path) == [wrong, absent, "no link"]
