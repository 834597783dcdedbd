"""The studio on another interface: nothing without the token, the page with it."""

from __future__ import annotations

import asyncio
import urllib.error
import urllib.request
from collections.abc import Iterator

import pytest

pytest.importorskip("viser")
pytest.importorskip("vpype")

from pandapen.studio import Studio

TOKEN = "a-test-token-0123456789"


@pytest.fixture(scope="module")
def gated() -> Iterator[Studio]:
    studio = Studio(host="127.0.0.1", port=0, token=TOKEN)
    studio.start()
    yield studio
    studio.stop()


def status_and_body(url: str) -> tuple[int, bytes]:
    try:
        with urllib.request.urlopen(url, timeout=10) as reply:
            return reply.status, reply.read()
    except urllib.error.HTTPError as error:
        return error.code, error.read()


def test_the_address_printed_carries_the_token(gated: Studio) -> None:
    assert gated.url.endswith(f"/{TOKEN}/")
    status, body = status_and_body(gated.url)
    assert status == 200
    assert b"<html" in body.lower()


@pytest.mark.parametrize("path", ["/", "/index.html", "/not-the-token/", f"/x{TOKEN}/"])
def test_a_request_without_the_token_gets_nothing(gated: Studio, path: str) -> None:
    port = gated.url.split(":")[2].split("/")[0]
    status, body = status_and_body(f"http://127.0.0.1:{port}{path}")
    assert status == 403
    assert body == b""


def websocket_opens(url: str) -> bool:
    import viser
    from websockets.asyncio.client import connect
    from websockets.exceptions import InvalidStatus
    from websockets.typing import Subprotocol

    protocol = Subprotocol(f"viser-v{viser.__version__}")

    async def attempt() -> bool:
        try:
            async with connect(
                url, subprotocols=[protocol], open_timeout=10, max_size=None
            ) as socket:
                await asyncio.wait_for(socket.recv(), timeout=10)
                return True
        except InvalidStatus:
            return False

    return asyncio.run(attempt())


def test_the_websocket_needs_the_token_too(gated: Studio) -> None:
    port = gated.url.split(":")[2].split("/")[0]
    assert not websocket_opens(f"ws://127.0.0.1:{port}/")
    assert websocket_opens(f"ws://127.0.0.1:{port}/{TOKEN}")


def test_loopback_needs_no_token_and_another_interface_gets_one() -> None:
    assert Studio(host="127.0.0.1").token is None
    assert Studio(host="localhost").token is None
    token = Studio(host="0.0.0.0").token
    assert token is not None
    assert len(token) >= 16
