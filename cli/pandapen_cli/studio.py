"""``pandapen studio``: serve the studio's page until Ctrl-C or SIGTERM."""

from __future__ import annotations

import threading
from typing import Any

import click

__all__ = ["run_studio"]


def run_studio(options: dict[str, Any]) -> None:
    """Start the studio, say where it is, serve until interrupted, then stop the arm."""
    from pandapen.studio import Studio

    studio = Studio(
        robot=options["robot"] or "panda", host=options["host"], port=options["port"],
        robot_host=options["robot_host"] or "", out_dir=options["out"],
        ignore_realtime_kernel=options["ignore_realtime_kernel"],
    )  # fmt: skip
    try:
        url = studio.start()
        click.echo(f"pandapen studio: open {url} in a browser (Ctrl-C stops it)", err=True)
        if studio.token is not None:
            click.echo(
                f"  listening on {options['host']}: only this address, with its token, opens "
                "the page; anyone who has it can move the arm",
                err=True,
            )
        threading.Event().wait()
    except KeyboardInterrupt:
        pass
    finally:
        studio.stop()
        click.echo("pandapen studio: stopped", err=True)
