"""Drake's Meshcat behind a front that validates what browsers send it.

Drake's Meshcat parses every websocket message it receives with msgpack and catches only
``bad_alloc``: one malformed message (a single byte 0xC1, or a valid map with a field of the
wrong type) ends its websocket thread, and the next call into it raises or aborts the
program. So the Meshcat of a run listens on a private loopback port, and the page the user
opens is served by this front:

- HTTP requests (the page, its scripts) are passed to Drake's Meshcat and answered as it
  answers them;
- messages from Drake's Meshcat to the browser pass untouched;
- messages from the browser are decoded here and only well-formed control events go on,
  re-encoded: ``{"type": "slider", "name": str, "value": finite number}`` and
  ``{"type": "button", "name": str}``. Anything else (undecodable bytes, other types, wrong
  field types, messages above MAX_MESSAGE_BYTES) is dropped and counted.

The private port is still a loopback port that a local process could find; the front keeps
the advertised one safe (see the README's note on live operation).
"""

from __future__ import annotations

import asyncio
import math
import socket
import threading

MAX_MESSAGE_BYTES = 4096
"""Largest browser message passed on [bytes] (a control event is below 100)."""
MAX_NAME_CHARS = 256
"""Longest control name passed on [characters]."""


def sanitized_control_event(message) -> bytes | None:
    """The msgpack bytes of a browser message that is a well-formed slider or button event,
    re-encoded with only the fields Drake reads; None for anything else."""
    import msgpack

    if not isinstance(message, (bytes, bytearray)) or len(message) > MAX_MESSAGE_BYTES:
        return None
    try:
        event = msgpack.unpackb(bytes(message), raw=False, strict_map_key=True)
    except Exception:  # msgpack raises many kinds (ExtraData, FormatError, ValueError, ...)
        return None
    if not isinstance(event, dict):
        return None
    kind, name = event.get("type"), event.get("name")
    if kind not in ("slider", "button") or not isinstance(name, str) or \
            len(name) > MAX_NAME_CHARS:
        return None
    if kind == "button":
        return msgpack.packb({"type": "button", "name": name})
    value = event.get("value")
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not math.isfinite(value) or abs(value) > 1e300:
        return None
    return msgpack.packb({"type": "slider", "name": name, "value": float(value)})


class GuardedMeshcat:
    """A Drake Meshcat (``.meshcat``, for visualizers and controls) on a private loopback
    port, with the validating front on ``host:port`` (port None: the first free of Drake's
    usual 7000-7099). ``dropped`` counts the browser messages refused."""

    def __init__(self, host: str = "127.0.0.1", port: int | None = None):
        from pydrake.geometry import Meshcat, MeshcatParams

        params = MeshcatParams()
        params.host = "127.0.0.1"
        params.port = 0
        self.meshcat = Meshcat(params)
        self._inner = f"127.0.0.1:{self.meshcat.port()}"
        self.dropped = 0
        self.passed = 0
        self._host = host
        self._ready = threading.Event()
        self._failure: BaseException | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread = threading.Thread(target=self._serve, args=(port,), daemon=True,
                                        name="meshcat-front")
        self._thread.start()
        self._ready.wait(10.0)
        if self._failure is not None:
            raise self._failure
        if not self._ready.is_set():
            raise RuntimeError("the Meshcat front did not start within 10 s")

    def web_url(self) -> str:
        return f"http://{self._host}:{self.port}"

    def _serve(self, port: int | None) -> None:
        try:
            loop = asyncio.new_event_loop()
            asyncio.set_event_loop(loop)
            self._loop = loop
            server = self._listen(port)
        except BaseException as e:  # reported to the constructor
            self._failure = e
            self._ready.set()
            return
        self._ready.set()
        try:
            loop.run_forever()
        finally:
            server.stop()
            loop.close()

    def _listen(self, port: int | None):
        import tornado.httpserver
        import tornado.web

        app = tornado.web.Application([(r"/.*", _handler(self))])
        candidates = [port] if port is not None else list(range(7000, 7100))
        for candidate in candidates:
            listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                listener.bind((self._host, candidate))
                listener.listen(16)
            except OSError:
                listener.close()
                if port is not None:
                    raise
                continue
            listener.setblocking(False)
            server = tornado.httpserver.HTTPServer(app)
            server.add_sockets([listener])
            self.port = listener.getsockname()[1]
            return server
        raise OSError(f"no free port for Meshcat in 7000-7099 on {self._host}")

    def close(self) -> None:
        """Stop the front (Drake's Meshcat stops when it is deleted)."""
        if self._loop is not None and self._thread.is_alive():
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(5.0)


def _handler(front: GuardedMeshcat):
    import tornado.httpclient
    import tornado.websocket

    class FrontHandler(tornado.websocket.WebSocketHandler):
        """The page's requests: plain GETs passed to Drake's Meshcat, the websocket piped."""

        async def get(self, *args, **kwargs):
            if self.request.headers.get("Upgrade", "").lower() != "websocket":
                await self._pass_http()
                return
            await super().get(*args, **kwargs)

        async def _pass_http(self):
            client = tornado.httpclient.AsyncHTTPClient()
            response = await client.fetch(f"http://{front._inner}{self.request.uri}",
                                          raise_error=False, request_timeout=10.0)
            self.set_status(response.code if response.code >= 100 else 502)
            if "Content-Type" in response.headers:
                self.set_header("Content-Type", response.headers["Content-Type"])
            if response.body:
                self.write(response.body)

        def check_origin(self, origin):
            return True  # the page is served from this port; Drake's Meshcat checks none

        async def open(self, *args, **kwargs):
            self.upstream = None
            self.upstream = await tornado.websocket.websocket_connect(
                f"ws://{front._inner}{self.request.uri}", max_message_size=1 << 30)
            asyncio.ensure_future(self._pump())

        async def _pump(self):
            while True:
                message = await self.upstream.read_message()
                if message is None:
                    self.close()
                    return
                try:
                    await self.write_message(message, binary=isinstance(message, bytes))
                except tornado.websocket.WebSocketClosedError:
                    return

        async def on_message(self, message):
            event = sanitized_control_event(message)
            if event is None or self.upstream is None:
                front.dropped += 1
                return
            front.passed += 1
            await self.upstream.write_message(event, binary=True)

        def on_close(self):
            if getattr(self, "upstream", None) is not None:
                self.upstream.close()

    return FrontHandler
