"""The two geometries side by side: closed forms of the seed's 0.0825 -> 0.088 m rounding."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen_cli.main import cli

ROUNDING_M = 0.088 - 0.0825


@pytest.fixture(scope="module")
def comparison() -> pp.GeometryComparison:
    return pp.compare_geometries(pp.CircleSpec(steps=400))


def test_start_points_differ_by_the_rounding_in_x_and_z(
    comparison: pp.GeometryComparison,
) -> None:
    # At q(0) the elbow offset points along +x before joint 4 and along +z after it
    # (q4 = pi/2), so a3 - 0.0825 adds to both coordinates of S.
    np.testing.assert_allclose(comparison.start_offset_m, [ROUNDING_M, 0.0, ROUNDING_M], atol=1e-12)
    np.testing.assert_allclose(
        comparison.rounding_offset_m[0], comparison.start_offset_m, atol=1e-12
    )
    assert comparison.rounding_distance_m[0] == pytest.approx(ROUNDING_M * math.sqrt(2), abs=1e-12)


def test_both_models_draw_their_own_circle(comparison: pp.GeometryComparison) -> None:
    for trace in (comparison.urdf, comparison.seed_dh):
        assert trace.max_position_error_m < 1e-6
        np.testing.assert_allclose(
            trace.circle.start_in_world - trace.circle.center_in_world, [0, 0, 0.1], atol=1e-12
        )


def test_jacobians_at_the_start_differ_only_in_the_linear_rows(
    comparison: pp.GeometryComparison,
) -> None:
    difference = comparison.jacobian_start_difference
    np.testing.assert_allclose(difference[3:], 0.0, atol=1e-12)
    # Lever arms change by the rounding at most (one offset per column, in x or z).
    assert np.abs(difference[:3]).max() == pytest.approx(ROUNDING_M, abs=1e-12)


def test_joint_trajectories_agree_to_milliradians(comparison: pp.GeometryComparison) -> None:
    largest = comparison.max_joint_difference_rad
    assert largest[2] == 0.0  # q3 locked on both
    assert 1e-4 < largest.max() < 5e-3


def test_the_rounding_is_the_only_difference(comparison: pp.GeometryComparison) -> None:
    assert comparison.max_exact_table_distance_m < 1e-12
    assert comparison.rounding_distance_m.max() <= 2 * ROUNDING_M


def test_cli_compare_reports_the_table_and_writes_the_figure(tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["compare", "--steps", "200", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "the rounding is the only difference" in result.stdout
    assert "7.78 mm" in result.stdout
    assert (tmp_path / "compare.png").stat().st_size > 50_000


def test_cli_compare_json(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        cli, ["compare", "--json", "--no-plot", "--steps", "200", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0
    report = json.loads(result.stdout)
    np.testing.assert_allclose(report["start_seed_dh"], [0.679, 0.0, 0.825], atol=1e-12)
    np.testing.assert_allclose(report["start_urdf"], [0.6735, 0.0, 0.8195], atol=1e-12)
    assert np.array(report["jacobian_start_urdf"]).shape == (6, 6)
    assert report["files"] == []
    assert not any(tmp_path.iterdir())


def test_cli_compare_has_no_model_option() -> None:
    result = CliRunner().invoke(cli, ["compare", "--model", "urdf"])
    assert result.exit_code == 2
    assert "No such option" in result.stderr
