"""ccbook.studies._sweeps: grid order, failed cells reported, serial = process pool = dask cluster, CLI."""

import csv
import json
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from ccbook.cli import main
from ccbook.errors import InvalidInput
from ccbook.studies._sweeps import MAX_CELLS, parse_axis, sweep

GRID = (("u_max", [3.0, 6.0]), ("w_bar", [1.0, 3.0, 5.0]))


@pytest.fixture(scope="module")
def serial():
    with ThreadPoolExecutor(1) as pool:
        return sweep("pendulum", *GRID, executor=pool)


def _same(a, b):
    assert (a.feasible == b.feasible).all() and (a.certified == b.certified).all()
    np.testing.assert_allclose(a.volume, b.volume, rtol=1e-6, equal_nan=True)
    assert a.reasons == b.reasons


def test_grid_shape_order_and_states(serial):
    assert serial.feasible.shape == (3, 2) and serial.xs.tolist() == [3.0, 6.0]
    assert serial.ys.tolist() == [1.0, 3.0, 5.0]
    # a larger disturbance never makes a design appear: feasibility is monotone down each column
    for j in range(2):
        col = serial.feasible[:, j]
        assert all(col[i] or not col[i + 1] for i in range(2))
    assert serial.feasible[0, 1], "u_max = 6, w_bar = 1 is the easiest cell and must be solvable"
    assert not serial.feasible.all(), "the grid reaches settings with no design"
    for (i, j), ok in np.ndenumerate(serial.feasible):
        assert np.isfinite(serial.volume[i, j]) == ok
        assert (serial.reasons[i][j] == "") == serial.certified[i, j]
    rows = serial.rows()
    assert [(r["u_max"], r["w_bar"]) for r in rows[:3]] == [(3.0, 1.0), (6.0, 1.0), (3.0, 3.0)]


def test_process_pool_gives_the_serial_result(serial):
    _same(sweep("pendulum", *GRID, workers=2), serial)


def test_dask_local_cluster_gives_the_serial_result(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cl:
        with distributed.Client(cl) as client:
            _same(sweep("pendulum", *GRID, executor=client.get_executor()), serial)


def test_bad_axes_fail_before_any_work():
    with pytest.raises(InvalidInput, match="u_max"):
        sweep("pendulum", ("u_max", [-1.0, 2.0]), ("w_bar", [1.0]))
    with pytest.raises(InvalidInput, match="must differ"):
        sweep("pendulum", ("u_max", [2.0]), ("u_max", [3.0]))
    with pytest.raises(InvalidInput, match="cells"):
        sweep("pendulum", ("u_max", np.linspace(1, 9, MAX_CELLS)), ("w_bar", [1.0, 2.0]))
    with pytest.raises(InvalidInput, match="KEY=LO:HI:N"):
        parse_axis("u_max=1:2")
    with pytest.raises(InvalidInput):
        parse_axis("u_max=3:1:4")


def test_cli_writes_csv_and_png(tmp_path, capsys):
    out = tmp_path / "map.csv"
    code = main(
        ["sweep", "pendulum", "--x", "u_max=3:6:2", "--y", "w_bar=1:5:3", "--workers", "1", "--out", str(out)]
    )
    assert code == 0
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6 and set(rows[0]) >= {"u_max", "w_bar", "feasible", "certified", "volume"}
    assert out.with_suffix(".png").stat().st_size > 1000
    assert "cells certified" in capsys.readouterr().out
    assert (
        main(
            [
                "sweep",
                "pendulum",
                "--x",
                "u_max=3:6:2",
                "--y",
                "w_bar=1:5:3",
                "--out",
                str(tmp_path / "m.txt"),
            ]
        )
        == 2
    )
    json.dumps(rows)
