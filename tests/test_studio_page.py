"""The studio in a real browser: playwright driving the system's chromium, headless.

The page loads with no request outside the server; an SVG is uploaded (and an XML bomb
refused with a message); the board moved; the plan reaches FEASIBLE; the preview plays;
a run on franky-sim reaches 100%; and Stop, pressed in a page opened mid-run after the
first was closed, stops the next. The browser tests run in CI (``.ci/run`` installs
chromium and starts franky-sim) and skip outside it without them.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from conftest import in_ci_or_skip, move_arm_to

pytest.importorskip("viser")
pytest.importorskip("vpype")

from pandapen.planning.approach import READY_POSE_RAD
from pandapen.studio import Studio

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "svg"
VIEW = {"width": 900, "height": 560}
"""Every page's size: software WebGL renders the scene at every frame, at a cost that grows
with its pixels; at 1400 x 900 the renderer held a core and, on a loaded machine, a page
test once stopped answering for over 40 minutes."""
BOMB = b"""<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;">]>
<svg xmlns="http://www.w3.org/2000/svg"><text>&lol2;</text></svg>"""


@pytest.fixture(scope="module")
def studio(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Studio]:
    if os.environ.get("PANDAPEN_TEST_ROBOT"):
        move_arm_to(os.environ["PANDAPEN_TEST_ROBOT"], READY_POSE_RAD)
    served = Studio(
        robot="fr3", port=0, robot_host=os.environ.get("PANDAPEN_TEST_ROBOT", ""),
        out_dir=tmp_path_factory.mktemp("studio"), ignore_realtime_kernel=True,
    )  # fmt: skip
    served.start()
    yield served
    served.stop()


@pytest.fixture
def page(browser: Any, studio: Studio) -> Iterator[Any]:
    opened = browser.new_page(viewport=VIEW)
    opened.goto(studio.url)
    opened.get_by_role("button", name="Stop", exact=True).wait_for(timeout=60_000)
    yield opened
    opened.close()


def row(page: Any, label: str) -> Any:
    """The panel's row of a control, found by its label."""
    return (
        page.locator("div.mantine-Flex-root")
        .filter(has=page.locator(f"label:text-is('{label}')"))
        .last
    )


def until(
    condition: Callable[[], bool], timeout_s: float, what: str, now: Callable[[], Any] = str
) -> None:
    """Wait for what the server holds to change (a page's own actions reach it later)."""
    end = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > end:
            pytest.fail(f"{what} did not happen within {timeout_s:g} s {now()}")
        time.sleep(0.1)


def upload(page: Any, name: str, content: bytes) -> None:
    with page.expect_file_chooser() as chooser:
        page.get_by_role("button", name="Upload SVG").click()
    chooser.value.set_files(files=[{"name": name, "mimeType": "image/svg+xml", "buffer": content}])


def draw_text(page: Any, studio: Studio, text: str, height_mm: float) -> None:
    """Type a text and its height in the Drawing tab, and draw it."""
    page.get_by_role("tab", name="Drawing").click()
    row(page, "Text").locator("input").fill(text)
    height = row(page, "Height [mm]").locator("input")
    height.fill(f"{height_mm:g}")
    height.press("Enter")
    page.get_by_role("button", name="Draw this text").click()
    # The page's actions reach the server one after the other: the height's redraw of the
    # drawing before (an SVG's two reads) may still run on a machine the tests keep busy.
    until(lambda: studio.session.source.text == text, 60, "the text")
    until(lambda: abs(studio.session.source.height_m - height_mm * 1e-3) < 1e-9, 60, "the height")


def plan_in_page(page: Any, studio: Studio) -> None:
    page.get_by_role("tab", name="Plan").click()
    page.get_by_role("button", name="Plan", exact=True).click()
    page.get_by_text("FEASIBLE on a real FR3").wait_for(timeout=600_000)
    until(lambda: studio.timeline is not None, 10, "the preview's timeline")


def test_the_page_loads_with_no_request_outside_the_server(browser: Any, studio: Studio) -> None:
    opened = browser.new_page(viewport=VIEW)
    requests: list[str] = []
    opened.on("request", lambda request: requests.append(request.url))
    opened.on("websocket", lambda socket: requests.append(socket.url))
    opened.goto(studio.url)
    opened.get_by_role("button", name="Stop", exact=True).wait_for(timeout=60_000)
    opened.get_by_text("Upload SVG").wait_for()
    time.sleep(2.0)  # the scene's meshes and the environment map arrive over the websocket
    opened.close()
    host = studio.url.split("/")[2]
    outside = [
        url
        for url in requests
        if url.split("/")[2] != host and not url.startswith(("data:", "blob:"))
    ]
    assert requests, "the page made no request at all"
    assert outside == []


def test_an_uploaded_svg_is_drawn_and_a_bomb_gets_a_message(page: Any, studio: Studio) -> None:
    upload(page, "logo.svg", (EXAMPLES / "logo.svg").read_bytes())
    until(lambda: studio.session.source.svg_name == "logo.svg", 60, "the upload")
    page.get_by_text("logo.svg: ").first.wait_for(timeout=10_000)
    strokes = len(studio.session.drawing.strokes)
    upload(page, "bomb.svg", BOMB)
    page.get_by_text("Upload refused").first.wait_for(timeout=30_000)
    page.get_by_text("document type or entities").first.wait_for()
    assert studio.session.source.svg_name == "logo.svg"
    assert len(studio.session.drawing.strokes) == strokes


def test_typing_the_boards_origin_moves_the_board(page: Any, studio: Studio) -> None:
    page.get_by_role("tab", name="Plan").click()
    before = studio.session.board
    z = row(page, "Board origin [m]").locator("input").nth(2)
    z.fill("0.7")
    z.press("Enter")
    until(lambda: abs(float(studio.session.board.origin_in_world[2]) - 0.7) < 1e-9, 10, "the move")
    moved = studio.session.board
    assert float(moved.origin_in_world[0]) == pytest.approx(
        float(before.origin_in_world[0]), abs=1e-4
    )
    assert list(moved.normal_in_world) == pytest.approx(list(before.normal_in_world))
    page.get_by_text("origin (0.673, 0.000, 0.700) m").wait_for(timeout=10_000)


def test_the_plan_reaches_feasible_and_the_preview_plays(page: Any, studio: Studio) -> None:
    draw_text(page, studio, "Hi", 30)
    plan_in_page(page, studio)
    page.get_by_text("what binds").wait_for()
    page.get_by_role("tab", name="Preview").click()
    page.get_by_role("button", name="Play").click()
    until(lambda: float(studio.gui.slider.value) > 0.5, 30, "the preview playing")
    page.get_by_text("nearest a limit").wait_for(timeout=10_000)
    page.get_by_role("button", name="Pause").click()
    until(lambda: page.get_by_role("button", name="Play").count() == 1, 10, "the pause")


def simulated_robot() -> str:
    host = os.environ.get("PANDAPEN_TEST_ROBOT")
    if not host:
        in_ci_or_skip("no franky-sim server (set PANDAPEN_TEST_ROBOT)")
    return str(host)


def start_run(page: Any, studio: Studio) -> None:
    page.get_by_role("tab", name="Robot").click()
    page.get_by_role("button", name="Run on the robot").click()
    page.get_by_text("Move the FR3 at").first.wait_for(timeout=120_000)
    page.get_by_role("button", name="Move", exact=True).click()


def test_a_run_on_franky_sim_reaches_100_percent(browser: Any, page: Any, studio: Studio) -> None:
    simulated_robot()
    if studio.session.plan is None:
        plan_in_page(page, studio)
    start_run(page, studio)
    # The run is the server's: the page that started it closes, a new one shows the end.
    page.close()
    until(lambda: studio.run.status().state not in ("ready", "running"), 600, "the run's end")
    again = browser.new_page(viewport=VIEW)
    again.goto(studio.url)
    again.get_by_role("tab", name="Robot").click()
    again.get_by_text("the drawing is done").wait_for(timeout=60_000)
    again.close()
    status = studio.run.status()
    assert status.state == "finished"
    assert status.share == 1.0
    assert studio.folder is not None
    assert (studio.folder / "drawing.parquet").is_file()
    assert (studio.folder / "executed.csv").is_file()


def test_stop_from_a_page_opened_mid_run_stops_it(browser: Any, page: Any, studio: Studio) -> None:
    simulated_robot()
    # A drawing long enough (about 30 s) to be still drawing when another page opens.
    draw_text(page, studio, "pandapen", 40)
    plan_in_page(page, studio)
    start_run(page, studio)
    page.close()  # the tab closes: the run goes on
    drawing = lambda: studio.run.status().state == "running" and studio.run.status().share > 0.05  # noqa: E731
    until(drawing, 120, "the run drawing", studio.run.status)
    again = browser.new_page(viewport=VIEW)
    again.goto(studio.url)
    again.get_by_role("tab", name="Robot").click()
    again.get_by_text("running").first.wait_for(timeout=60_000)
    again.get_by_role("button", name="Stop", exact=True).click()
    until(lambda: studio.run.status().state == "stopped", 30, "the stop", studio.run.status)
    assert studio.run.status().message == "stopped: stopped from the studio"
    share = studio.run.status().share
    assert share < 1.0
    again.get_by_text("stopped").first.wait_for(timeout=10_000)
    time.sleep(1.0)
    assert studio.run.status().share == share  # nothing more drawn after the stop
    again.close()
