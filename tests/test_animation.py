"""The HTML animation, opened in a real headless browser: the arm is drawn, and offline."""

from __future__ import annotations

import os
import shutil
import socketserver
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import pandapen as pp
from pandapen.viz.animation import BACKGROUND_RGB
from pandapen.viz.snapshot import stick_points
from pandapen_cli.main import cli

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

# Domains of Chrome's own background services (sign-in, time, component and hint updates,
# safe browsing): the browser contacts hosts under them whatever the page, even with
# --disable-background-networking, and which ones varies from run to run (an exact host
# list made this test fail now and then). A page request goes anywhere else.
BROWSER_SERVICE_DOMAINS = ("google.com", "googleapis.com", "gvt1.com", "gstatic.com")


def browser_service(name: str) -> bool:
    """Whether ``name`` is a host of the browser's own services."""
    return any(name == d or name.endswith("." + d) for d in BROWSER_SERVICE_DOMAINS)


class _Recorder(socketserver.ThreadingTCPServer):
    """A proxy that answers nothing and records every request the browser makes."""

    daemon_threads = True
    allow_reuse_address = True

    def __init__(self) -> None:
        self.requests: list[str] = []
        super().__init__(("127.0.0.1", 0), _RecordRequest)


class _RecordRequest(socketserver.StreamRequestHandler):
    def handle(self) -> None:
        line = self.rfile.readline().decode("latin-1").strip()
        assert isinstance(self.server, _Recorder)
        self.server.requests.append(line)
        self.wfile.write(b"HTTP/1.1 403 Forbidden\r\nContent-Length: 0\r\n\r\n")


def host(request_line: str) -> str:
    """The host of ``CONNECT host:443 ...`` or ``GET http://host/... ...``."""
    target = request_line.split()[1]
    target = target.split("://", 1)[-1]
    return target.split("/", 1)[0].rsplit(":", 1)[0]


def page_hosts(proxy: _Recorder) -> set[str]:
    """Hosts requested beyond the browser's own services, and forget the requests."""
    hosts = {host(line) for line in proxy.requests if line}
    proxy.requests.clear()
    return {name for name in hosts if not browser_service(name)}


@pytest.fixture(scope="module")
def proxy() -> Iterator[_Recorder]:
    server = _Recorder()
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield server
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory, model: pp.PenModel) -> Path:
    trace = pp.trace_circle(model, pp.CircleSpec(steps=200))
    return pp.animate_trace(model, trace, tmp_path_factory.mktemp("page") / "draw.html")


def screenshot(page: Path, proxy: _Recorder, folder: Path, time_ms: int) -> np.ndarray:
    """Open ``page`` in headless chromium, every request sent to ``proxy``; return the pixels."""
    if CHROMIUM is None:
        if os.environ.get("CI") == "true":
            pytest.fail("chromium is not installed (.ci/run installs Debian's chromium)")
        pytest.skip("chromium is not installed: the browser tests run in CI (.ci/run installs it)")
    shot = folder / f"shot_{time_ms}.png"
    port = proxy.server_address[1]
    # Without a session bus chromium's D-Bus calls fail at once instead of waiting; a run
    # that still hangs (seen once in several full test runs, at start-up) is killed and
    # run once more with a fresh profile.
    environment = {**os.environ, "DBUS_SESSION_BUS_ADDRESS": "disabled:"}
    for attempt in range(2):
        try:
            _chromium(
                page, shot, folder / f"profile_{time_ms}_{attempt}", port, time_ms, environment
            )
            break
        except subprocess.TimeoutExpired:
            if attempt == 1:
                raise
    return np.asarray(Image.open(shot).convert("RGB"), dtype=np.int64)


def _chromium(
    page: Path, shot: Path, profile: Path, port: int, time_ms: int, environment: dict[str, str]
) -> None:
    assert CHROMIUM is not None
    subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
            "--disable-sync",
            "--disable-domain-reliability",
            "--disable-features=NetworkTimeServiceQuerying,OptimizationHints,MediaRouter",
            f"--user-data-dir={profile}",
            "--enable-unsafe-swiftshader",
            "--use-angle=swiftshader",
            # Every request, loopback included, goes to the recorder.
            f"--proxy-server=http://127.0.0.1:{port}",
            "--proxy-bypass-list=<-loopback>",
            "--window-size=800,600",
            f"--virtual-time-budget={time_ms}",
            f"--screenshot={shot}",
            page.as_uri(),
        ],
        check=True,
        capture_output=True,
        timeout=90,
        env=environment,
    )


def test_the_page_is_one_self_contained_file(page: Path) -> None:
    html = page.read_text(encoding="utf-8")
    assert "<script src=" not in html  # the viewer is inlined, not loaded
    assert "data:application/octet-binary;base64," in html  # scene, meshes and animation
    assert page.stat().st_size > 1_000_000  # the Panda's meshes are in it
    # The animation command waits for every object of the scene (see _in_order).
    assert "Promise.all(scene.map" in html
    assert html.count('fetch("data:') == 1


def test_the_browser_draws_the_arm_and_makes_no_request(
    page: Path, proxy: _Recorder, tmp_path: Path
) -> None:
    # The meshes decode while the page runs: give it time, then compare two instants.
    early = screenshot(page, proxy, tmp_path, 1500)
    late = screenshot(page, proxy, tmp_path, 4500)
    assert page_hosts(proxy) == set()
    background = np.array(BACKGROUND_RGB) * 255
    for pixels in (early, late):
        scene = pixels[30:, :]  # below the controls bar
        drawn = np.abs(scene - background).sum(axis=2) > 30
        # The arm and the board stand in the middle of the picture.
        height, width = drawn.shape
        middle = drawn[: height * 2 // 3, width // 4 : width * 4 // 5]
        assert middle.mean() > 0.03
        assert drawn[height * 3 // 4 :, :].mean() < 0.01  # nothing but background below
        white = (scene > 225).all(axis=2).sum()  # the Panda's white links
        assert white > 1000

    # The ink trail (bluish, shaded) grows between the two instants.
    def ink(pixels: np.ndarray) -> int:
        red, green, blue = pixels[..., 0], pixels[..., 1], pixels[..., 2]
        return int(((blue - red > 10) & (blue - green > 10) & (red < 140)).sum())

    assert ink(late) > ink(early) + 30
    # It plays: the arm has moved between the two instants.
    moved = np.abs(early - late).sum(axis=2) > 60
    assert moved.sum() > 200


def test_the_recorder_would_catch_a_request_of_the_page(proxy: _Recorder, tmp_path: Path) -> None:
    # The control: a page that loads one image from the network.
    leaky = tmp_path / "leaky.html"
    leaky.write_text('<html><body><img src="https://cdn.example.org/x.png"></body></html>')
    proxy.requests.clear()
    screenshot(leaky, proxy, tmp_path, 500)
    assert page_hosts(proxy) == {"cdn.example.org"}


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
