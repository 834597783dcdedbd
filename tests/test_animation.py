"""The HTML animation, opened in a real headless browser: the arm is drawn, and offline."""

from __future__ import annotations

import io
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import pandapen as pp
from pandapen.viz.animation import BACKGROUND_RGB
from pandapen.viz.snapshot import stick_points
from pandapen_cli.main import cli


def in_the_middle_the_arm(pixels: np.ndarray) -> bool:
    """Whether the picture shows the arm and the board, with background below them."""
    background = np.array(BACKGROUND_RGB) * 255
    scene = pixels[30:, :]  # below the controls bar
    drawn = np.abs(scene - background).sum(axis=2) > 30
    height, width = drawn.shape
    middle = drawn[: height * 2 // 3, width // 4 : width * 4 // 5]
    white = (scene > 225).all(axis=2).sum()  # the Panda's white links
    return bool(middle.mean() > 0.03 and drawn[height * 3 // 4 :, :].mean() < 0.01 and white > 1000)


def ink(pixels: np.ndarray) -> int:
    """Pixels of the ink trail (bluish, shaded)."""
    red, green, blue = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    return int(((blue - red > 10) & (blue - green > 10) & (red < 140)).sum())


def pixels_of(opened: Any) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(opened.screenshot())).convert("RGB"), dtype=np.int64)


def first(opened: Any, condition: Callable[[np.ndarray], bool], what: str) -> np.ndarray:
    """The first screenshot that meets ``condition``.

    The page is judged by what it shows: the meshes decode and the animation plays at the
    pace the machine allows, so the only bound is a generous one on a hung browser.
    """
    end = time.monotonic() + PATIENCE_S
    while True:
        pixels = pixels_of(opened)
        if condition(pixels):
            return pixels
        if time.monotonic() > end:
            pytest.fail(f"{what} did not show within {PATIENCE_S:g} s")
        time.sleep(0.25)


PATIENCE_S = 300.0
NETWORK = re.compile(r"^(https?|wss?|ftp)://")


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory, model: pp.PenModel) -> Path:
    trace = pp.trace_circle(model, pp.CircleSpec(steps=200))
    return pp.animate_trace(model, trace, tmp_path_factory.mktemp("page") / "draw.html")


def opened_recording(browser: Any, page: Path) -> tuple[Any, list[str]]:
    """``page`` opened in the browser, with the list every request it makes goes to."""
    opened = browser.new_page(viewport={"width": 800, "height": 600})
    requests: list[str] = []
    opened.on("request", lambda request: requests.append(request.url))
    opened.on("websocket", lambda socket: requests.append(socket.url))
    opened.route(NETWORK, lambda route: route.abort())  # recorded, never sent
    opened.goto(page.as_uri(), wait_until="load", timeout=PATIENCE_S * 1000)
    return opened, requests


def outside(requests: list[str], page: Path) -> list[str]:
    """The requests for anything but the page itself and the data it carries."""
    return [
        url for url in requests if url != page.as_uri() and not url.startswith(("data:", "blob:"))
    ]


def test_the_page_is_one_self_contained_file(page: Path) -> None:
    html = page.read_text(encoding="utf-8")
    assert "<script src=" not in html  # the viewer is inlined, not loaded
    assert "data:application/octet-binary;base64," in html  # scene, meshes and animation
    assert page.stat().st_size > 1_000_000  # the Panda's meshes are in it
    # The animation command waits for every object of the scene (see _in_order).
    assert "Promise.all(scene.map" in html
    assert html.count('fetch("data:') == 1


def test_the_browser_draws_the_arm_and_makes_no_request(browser: Any, page: Path) -> None:
    opened, requests = opened_recording(browser, page)
    try:
        early = first(opened, in_the_middle_the_arm, "the arm and the board")
        # It plays: the ink trail grows and the arm moves (or the wait fails the test).
        first(
            opened,
            lambda pixels: (
                in_the_middle_the_arm(pixels)
                and ink(pixels) > ink(early) + 30
                and (np.abs(early - pixels).sum(axis=2) > 60).sum() > 200
            ),
            "a longer ink trail and the arm moved",
        )
    finally:
        opened.close()
    assert requests, "the page made no request at all"
    assert outside(requests, page) == []


def test_the_recording_would_catch_a_request_of_the_page(browser: Any, tmp_path: Path) -> None:
    # The control: a page that loads one image from the network.
    leaky = tmp_path / "leaky.html"
    leaky.write_text('<html><body><img src="https://cdn.example.org/x.png"></body></html>')
    opened, requests = opened_recording(browser, leaky)
    opened.close()
    assert outside(requests, leaky) == ["https://cdn.example.org/x.png"]


def test_cli_animate_writes_the_page(tmp_path: Path) -> None:
    target = tmp_path / "draw.html"
    result = CliRunner().invoke(
        cli,
        [
            "trace",
            "--steps",
            "100",
            "--model",
            "seed-dh",
            "--animate",
            str(target),
            "--json",
            "--no-plot",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 0, result.output
    assert result.stdout.lstrip().startswith("{")  # meshcat's own messages kept off stdout
    assert str(target) in result.stdout
    assert target.stat().st_size > 100_000
    assert not list(tmp_path.glob(".draw*"))  # no temporary left behind


def test_snapshot_is_a_picture_of_the_arm(model: pp.PenModel, tmp_path: Path) -> None:
    trace = pp.trace_circle(model, pp.CircleSpec(steps=100))
    path = pp.plot_snapshot(model, trace, tmp_path / "snap.png")
    pixels = np.asarray(Image.open(path).convert("RGB"))
    assert pixels.shape[0] > 500
    assert (pixels < 200).any(axis=2).mean() > 0.02
    # The stick figure ends at the pen tip, on the circle.
    points = stick_points(model, trace.q_rad[0])
    np.testing.assert_allclose(points[-1], trace.pen_tip_in_world[0], atol=1e-12)
    np.testing.assert_allclose(points[0], 0.0)


def test_without_meshcat_the_message_says_how_to_install_it(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setitem(sys.modules, "meshcat", None)  # import meshcat raises ImportError
    target = tmp_path / "draw.html"
    result = CliRunner().invoke(
        cli, ["trace", "--steps", "50", "--animate", str(target), "--out", str(tmp_path)]
    )
    assert result.exit_code == 1
    assert "pip install 'pandapen[viz]'" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not target.exists()
    assert not (tmp_path / "trace.csv").exists()  # refused before any work


def test_an_unwritable_animation_path_is_refused_before_any_work(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = CliRunner().invoke(
        cli, ["trace", "--animate", str(blocker / "draw.html"), "--out", str(tmp_path / "out")]
    )
    assert result.exit_code == 1
    assert "cannot write" in result.stderr
    assert not (tmp_path / "out").exists()
