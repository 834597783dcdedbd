"""The studio's door for other machines: nothing without the token printed at start.

The page itself (viser's server) always listens on loopback. To serve another
interface, a ``Gate`` listens there and forwards to loopback only what carries the
token in its path: the page at ``/TOKEN/`` (viser's client connects its websocket to the
page's own path, ``/TOKEN``), and that websocket. Any other request gets an empty 403,
and a websocket without the token is refused before it is opened.
"""

from __future__ import annotations

import asyncio
import contextlib
import http
import secrets
import threading
import urllib.request
from typing import Any

__all__ = ["Gate", "new_token"]


def new_token() -> str:
    """A fresh token for a studio's address (URL-safe, 128 bits)."""
    return secrets.token_urlsafe(16)


class Gate:
    """Forward token-bearing requests from ``host:port`` to the studio on loopback.

    Args:
        host: The interface to listen on (``0.0.0.0`` for every one).
        port: Its port (0: any free one; ``port`` tells which after ``start``).
        inner_port: The loopback port of the studio's own server.
        token: The token a request's path must begin with.
    """

    def __init__(self, host: str, port: int, inner_port: int, token: str) -> None:
        self.host, self.port, self.token = host, port, token
        self._inner = f"127.0.0.1:{inner_port}"
        self._page: bytes | None = None
        self._loop = asyncio.new_event_loop()
        self._ready = threading.Event()
        self._done: asyncio.Event | None = None
        self._thread = threading.Thread(target=self._serve, name="pandapen-gate", daemon=True)
        self._error: BaseException | None = None

    def start(self) -> None:
        """Listen (returns once listening).

        Raises:
            OSError: If the address cannot be listened on.
        """
        self._thread.start()
        self._ready.wait()
        if self._error is not None:
            raise self._error

    def stop(self) -> None:
        """Stop listening and close every forwarded connection."""
        if self._done is not None:
            self._loop.call_soon_threadsafe(self._done.set)
        self._thread.join(timeout=5.0)

    def _allowed(self, path: str) -> bool:
        first = path.split("?", 1)[0].strip("/").split("/", 1)[0]
        return secrets.compare_digest(first, self.token)

    def _serve(self) -> None:
        asyncio.set_event_loop(self._loop)
        try:
            self._loop.run_until_complete(self._main())
        except BaseException as error:  # reported to start's caller
            self._error = error
            self._ready.set()
        finally:
            self._loop.close()

    async def _main(self) -> None:
        from websockets.asyncio.server import serve
        from websockets.datastructures import Headers
        from websockets.http11 import Response

        def refuse() -> Response:
            return Response(http.HTTPStatus.FORBIDDEN, "Forbidden", Headers(), b"")

        def process_request(_connection: Any, request: Any) -> Response | None:
            if not self._allowed(request.path):
                return refuse()
            if request.headers.get("Upgrade", "").lower() == "websocket":
                return None  # the websocket: forwarded by the handler
            page = self._index()
            headers = Headers({"Content-Type": "text/html; charset=utf-8"})
            headers["Content-Length"] = str(len(page))
            return Response(http.HTTPStatus.OK, "OK", headers, page)

        def protocol(_connection: Any, offered: Any) -> Any:
            return next((p for p in offered if p.startswith("viser-v")), None)

        self._done = asyncio.Event()
        async with serve(
            self._forward, self.host, self.port, process_request=process_request,
            select_subprotocol=protocol, max_size=50 * 1024 * 1024, compression=None,
        ) as server:  # fmt: skip
            sockets = server.sockets
            if sockets:
                self.port = int(sockets[0].getsockname()[1])
            self._ready.set()
            await self._done.wait()

    def _index(self) -> bytes:
        if self._page is None:
            with urllib.request.urlopen(f"http://{self._inner}/", timeout=10) as reply:
                self._page = reply.read()
        return self._page

    async def _forward(self, outer: Any) -> None:
        from websockets.asyncio.client import connect

        protocols = [outer.subprotocol] if outer.subprotocol else None
        async with connect(
            f"ws://{self._inner}", subprotocols=protocols, max_size=50 * 1024 * 1024,
            compression=None,
        ) as inner:  # fmt: skip

            async def pump(source: Any, sink: Any) -> None:
                with contextlib.suppress(Exception):
                    async for message in source:
                        await sink.send(message)
                with contextlib.suppress(Exception):
                    await sink.close()

            await asyncio.gather(pump(outer, inner), pump(inner, outer))
