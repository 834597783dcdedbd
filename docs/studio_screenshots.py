"""The studio's screenshots in the docs and the README: ``make docs-figures`` runs this.

A studio on a free port, headless chromium through playwright: the logo uploaded and
planned (the Plan tab), its preview half played (the Preview tab), the placement map,
and with a franky-sim server at ``PANDAPEN_TEST_ROBOT`` the question before a run.
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

from pandapen.studio import Studio

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"
ARGS = [
    "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--no-first-run",
]  # fmt: skip


def main() -> None:
    """Take the pictures into docs/figures."""
    robot = os.environ.get("PANDAPEN_TEST_ROBOT", "")
    studio = Studio(robot="fr3", port=0, robot_host=robot, out_dir=ROOT / "out" / "studio",
                    ignore_realtime_kernel=True)  # fmt: skip
    studio.start()
    try:
        with sync_playwright() as driver:
            chromium = shutil.which("chromium")
            browser = driver.chromium.launch(executable_path=chromium, args=ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 860})
            page.goto(studio.url)
            page.get_by_role("button", name="Upload SVG").wait_for(timeout=60_000)
            with page.expect_file_chooser() as chooser:
                page.get_by_role("button", name="Upload SVG").click()
            chooser.value.set_files(str(ROOT / "examples" / "svg" / "logo.svg"))
            page.get_by_text("logo.svg: ").first.wait_for(timeout=60_000)
            height = (
                page.locator("div.mantine-Flex-root")
                .filter(has=page.locator("label:text-is('Height [mm]')"))
                .last.locator("input")
            )
            height.fill("120")
            height.press("Enter")
            page.get_by_text("120 mm").first.wait_for(timeout=30_000)
            page.get_by_role("tab", name="Plan").click()
            page.get_by_role("button", name="Plan", exact=True).click()
            page.get_by_text("FEASIBLE on a real FR3").wait_for(timeout=600_000)
            for close in page.locator("button.mantine-Notification-closeButton").all():
                close.click()
            page.screenshot(path=FIGURES / "studio-plan.png")
            page.get_by_role("tab", name="Preview").click()
            page.get_by_role("button", name="Play").click()
            time.sleep(9.0)
            page.get_by_role("button", name="Pause").click()
            time.sleep(1.0)
            page.screenshot(path=FIGURES / "studio-preview.png")
            page.get_by_role("tab", name="Plan").click()
            page.get_by_role("button", name="Map where it fits").click()
            page.get_by_text("Click one to move the board").wait_for(timeout=600_000)
            time.sleep(2.0)
            page.screenshot(path=FIGURES / "studio-place.png")
            if robot:
                page.get_by_role("tab", name="Robot").click()
                page.get_by_role("button", name="Run on the robot").click()
                page.get_by_role("button", name="Move", exact=True).wait_for(timeout=120_000)
                time.sleep(1.0)
                page.screenshot(path=FIGURES / "studio-run.png")
                page.get_by_role("button", name="Cancel").click()
            browser.close()
    finally:
        studio.stop()


if __name__ == "__main__":
    sys.exit(main())
