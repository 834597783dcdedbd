"""Placement: boards of a region, screening, full plans, a process pool and a Dask cluster."""

from __future__ import annotations

import csv
import json
import math
import shlex
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from conftest import on_a_terminal
from pandapen.planning.placement import Candidate, candidates
from pandapen.planning.placement_screen import evaluate
from pandapen_cli.main import cli

SMALL = pp.text_drawing("o", height_m=0.02)
TIMING = pp.StrokeTiming(rate_hz=50.0)
REGION = pp.PlacementRegion(x_m=(0.5, 0.55), z_m=(0.6, 0.6), step_m=0.05)


def _key(table: pp.PlacementTable) -> list[tuple[object, ...]]:
    return [
        (r.candidate.index, r.screened, r.traced, r.planned, r.feasible,
         round(r.worst_margin_rad, 6) if math.isfinite(r.worst_margin_rad) else None,
         None if r.duration_s is None else round(r.duration_s, 6))
        for r in table.rows
    ]  # fmt: skip


@pytest.mark.parametrize("tilt_deg", [0.0, 30.0, 45.0, 90.0])
def test_a_board_faces_the_base_and_tilts_about_its_right_axis(tilt_deg: float) -> None:
    board = pp.board_at((0.3, 0.4, 0.5), tilt_deg)
    towards = -np.array([0.3, 0.4, 0.0]) / 0.5
    t = math.radians(tilt_deg)
    np.testing.assert_allclose(
        board.normal_in_world,
        math.cos(t) * towards + math.sin(t) * np.array([0, 0, 1.0]),
        atol=1e-12,
    )
    # Its right stays horizontal whatever the tilt, and the board's frame is orthonormal.
    np.testing.assert_allclose(board.right_in_world[2], 0.0, atol=1e-12)
    np.testing.assert_allclose(board.up_in_world @ board.normal_in_world, 0.0, atol=1e-12)


def test_a_region_holds_every_origin_and_tilt_of_its_grid() -> None:
    region = pp.PlacementRegion(kind="free", x_m=(0.4, 0.6), z_m=(0.2, 0.5), step_m=0.1,
                                tilt_step_deg=30.0)  # fmt: skip
    found = candidates(region)
    assert len(found) == 3 * 4 * 4  # x 0.4..0.6, z 0.2..0.5, tilts 0, 30, 60, 90
    assert [c.index for c in found] == list(range(len(found)))
    with pytest.raises(pp.InvalidParameterError, match="tilt"):
        pp.PlacementRegion(tilt_deg=(0.0, 120.0))
    with pytest.raises(pp.InvalidParameterError, match="kind"):
        pp.PlacementRegion(kind="wall")


def test_the_screening_refuses_a_board_out_of_reach_and_passes_one_that_draws() -> None:
    far, near = pp.board_at((1.4, 0.0, 0.5), 0.0), pp.board_at((0.55, 0.0, 0.5), 0.0)
    rows = [
        evaluate(("screen", SMALL, Candidate(k, (0, 0, 0), 0, b),
                  TIMING, {}))
        for k, b in enumerate((far, near))
    ]  # fmt: skip
    assert not rows[0].screened
    assert "reach" in rows[0].reason
    assert rows[1].screened
    assert rows[1].traced
    # The screening's margin is an independent measure: a full plan keeps within it too.
    assert 0.0 < rows[1].worst_margin_rad < 1.5


def test_place_plans_the_best_and_a_process_pool_gives_the_same_table() -> None:
    alone = pp.place(SMALL, REGION, TIMING, full=2, jobs=1, from_rad=None)
    pooled = pp.place(SMALL, REGION, TIMING, full=2, jobs=2, from_rad=None)
    assert _key(alone) == _key(pooled)
    assert alone.planned == 2
    best = alone.best
    assert best is not None
    assert best.feasible
    # The best placement is what plan_drawing itself accepts.
    plan = pp.plan_drawing(SMALL, best.candidate.board, TIMING, from_rad=None)
    assert plan.feasible


def test_a_dask_cluster_gives_the_same_table_as_the_local_pool() -> None:
    distributed = pytest.importorskip("distributed")
    local = pp.place(SMALL, REGION, TIMING, full=1, jobs=1, from_rad=None)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        remote = pp.place(
            SMALL, REGION, TIMING, full=1, scheduler=cluster.scheduler_address, from_rad=None
        )
    assert _key(local) == _key(remote)


def test_the_cli_prints_a_placement_that_draw_then_accepts(tmp_path: Path) -> None:
    runner = CliRunner()
    common = ["--text", "o", "--height", "0.02", "--rate", "50"]
    placed = runner.invoke(
        cli,
        ["place", *common, "--x", "0.5:0.55", "--z", "0.6", "--step", "0.05", "--full", "1",
         "--jobs", "1", "--out", str(tmp_path / "place")],
    )  # fmt: skip
    assert placed.exit_code == 0, placed.output
    with (tmp_path / "place" / "place.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 2
    assert {"x", "z", "tilt_deg", "feasible", "first_limit", "worst_margin_rad"} <= set(rows[0])
    assert (tmp_path / "place" / "place.png").stat().st_size > 10_000
    line = next(x for x in placed.output.splitlines() if "draw it with:" in x)
    arguments = shlex.split(line.split("draw it with:")[1])
    drawn = runner.invoke(
        cli, ["draw", *common, *arguments, "--no-plot", "--out", str(tmp_path / "draw")]
    )
    assert drawn.exit_code == 0, drawn.output
    assert "FEASIBLE" in drawn.output


def test_a_refusal_names_a_nearby_board_that_then_draws(tmp_path: Path) -> None:
    # Too low for the arm to point the pen into the board: 0.1 m lower works.
    runner = CliRunner()
    logo = str(Path(__file__).parent.parent / "examples" / "svg" / "logo.svg")
    common = [logo, "--width", "0.12", "--rate", "50", "--no-plot"]
    asked = ["--board-origin", "0.45,0,0.3", "--board-normal", "-1,0,0", "--board-up", "0,0,1"]
    refused = runner.invoke(cli, ["draw", *common, *asked, "--out", str(tmp_path / "a")])
    assert refused.exit_code == 3
    line = next(x for x in refused.output.splitlines() if "what works nearby" in x)
    arguments = shlex.split(line.split("draw it with")[1])
    drawn = runner.invoke(cli, ["draw", *common, *arguments, "--out", str(tmp_path / "b")])
    assert drawn.exit_code == 0, drawn.output
    assert not (tmp_path / "a" / "drawing.parquet").exists()


def test_progress_shows_on_a_terminal_and_never_in_json(tmp_path: Path) -> None:
    arguments = ["place", "--text", "o", "--height", "0.02", "--rate", "50", "--x", "0.5:0.55",
                 "--z", "0.6", "--step", "0.05", "--full", "1", "--jobs", "1", "--no-plot",
                 "--out", str(tmp_path)]  # fmt: skip
    stdout, shown = on_a_terminal(arguments)
    assert "screening" in shown
    assert "planning" in shown
    assert "screening" not in stdout
    stdout, shown = on_a_terminal([*arguments, "--json"])
    assert "screening" not in shown
    assert json.loads(stdout)["candidates"] == 2


def test_a_scheduler_that_is_not_an_address_or_not_there_says_so_in_one_line(
    tmp_path: Path,
) -> None:
    pytest.importorskip("distributed")
    for scheduler, code, said in (
        ("notaurl", 2, "invalid --scheduler 'notaurl'"),
        ("tcp://127.0.0.1:1", 4, "cannot connect to the Dask scheduler at tcp://127.0.0.1:1"),
    ):
        result = CliRunner().invoke(
            cli, ["place", "--text", "I", "--x", "0.5", "--z", "0.5", "--scheduler", scheduler,
                  "--no-plot", "--out", str(tmp_path)],
        )  # fmt: skip
        assert result.exit_code == code, result.output
        assert said in result.stderr
        assert result.stderr.count("\n") == 1


def test_place_reaches_a_board_that_draw_plans(tmp_path: Path) -> None:
    # The logo at (0.6, 0, 0.5): draw plans it FEASIBLE; place's screening once found "0
    # where the pen reaches the drawing" there (two IK guesses a corner, one per roll).
    logo = Path(__file__).resolve().parents[1] / "examples" / "svg" / "logo.svg"
    result = CliRunner().invoke(
        cli, ["place", str(logo), "--width", "0.12", "--x", "0.6", "--z", "0.5", "--jobs", "1",
              "--no-plot", "--json", "--out", str(tmp_path)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["screened"] == 1
    assert report["feasible"] == 1
    assert report["best"]["origin"] == [0.6, 0.0, 0.5]


def test_a_suggested_board_never_reads_minus_zero() -> None:
    from pandapen.planning.place import _xyz

    assert _xyz(np.array([-1e-9, -0.004, 0.7071])) == "0.00,0.00,0.71"


def test_the_places_on_a_fixed_board_keep_its_plane_and_the_drawing_on_it() -> None:
    board = pp.Board((0.55, 0.0, 0.35), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.3, 0.2))
    region = pp.PlacementRegion(step_m=0.05, on_board=board)
    found = candidates(region, (0.1, 0.05))
    # Right: (0.3 - 0.1) / 2 = 0.1 either way, 5 places; up: (0.2 - 0.05) / 2 = 0.075, 3.
    assert len(found) == 15
    assert any(np.allclose(c.board.origin_in_world, board.origin_in_world) for c in found)
    for c in found:
        moved = c.board
        np.testing.assert_allclose(moved.normal_in_world, board.normal_in_world, atol=1e-12)
        np.testing.assert_allclose(moved.up_in_world, board.up_in_world, atol=1e-12)
        shift = moved.origin_in_world - board.origin_in_world
        assert abs(float(shift @ board.normal_in_world)) < 1e-12  # in the board's plane
        u, v = float(shift @ board.right_in_world), float(shift @ board.up_in_world)
        assert abs(u) <= 0.1 + 1e-12  # the drawing stays on it
        assert abs(v) <= 0.075 + 1e-12
        # The candidate covers the whole fixed board (its collision model is all of it).
        assert moved.size_m[0] >= 0.3 + 2 * abs(u) - 1e-12
        assert moved.size_m[1] >= 0.2 + 2 * abs(v) - 1e-12
        np.testing.assert_allclose(c.tilt_deg, 45.0, atol=1e-9)
    # A drawing as large as the board has one place: the board's own.
    assert len(candidates(region, (0.3, 0.2))) == 1


def test_place_on_a_located_board_prints_a_place_that_check_accepts_with_the_file(
    tmp_path: Path,
) -> None:
    from pandapen.io import BoardRecord, board_file_text

    located = tmp_path / "board.json"
    board = pp.Board((0.5, 0.0, 0.6), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.2, 0.1))
    located.write_text(board_file_text(BoardRecord(board, "located", 0.001)))
    runner = CliRunner()
    common = ["--text", "o", "--height", "0.02", "--rate", "50"]
    placed = runner.invoke(
        cli,
        ["place", *common, "--board", str(located), "--step", "0.05", "--full", "1",
         "--jobs", "1", "--no-plot", "--out", str(tmp_path / "place")],
    )  # fmt: skip
    assert placed.exit_code == 0, placed.output
    assert f"places on the board of {located}" in placed.output
    line = next(x for x in placed.output.splitlines() if "draw it with:" in x)
    arguments = shlex.split(line.split("draw it with:")[1])
    assert "--touch-band" in arguments
    assert arguments[arguments.index("--touch-band") + 1] == "1"
    drawn = runner.invoke(
        cli,
        ["draw", *common, *arguments, "--rate", "1000", "--no-plot", "--out",
         str(tmp_path / "draw")],
    )  # fmt: skip
    assert drawn.exit_code == 0, drawn.output
    checked = runner.invoke(cli, ["check", str(tmp_path / "draw"), "--board", str(located)])
    assert checked.exit_code == 0, checked.output
    # The file is the region: a region's own options with it are refused.
    refused = runner.invoke(cli, ["place", *common, "--board", str(located), "--x", "0.5"])
    assert refused.exit_code == 2
    assert "--board with --x" in refused.stderr
