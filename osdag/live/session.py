"""Running the live view beside a run: the address, the token, the server thread, the end.

`open_live(plan, "HOST:PORT", ...)` (an `OsdagError` that says why when it cannot) builds the run's `Feed`, binds the address (a clear
`OsdagError` when it cannot), starts the web server (uvicorn, in a thread of its own) and
prints where it is. The run then goes on in the calling thread with `live.feed` and `live.people`; at
the end `live.end(result)` shows the `--json` figures, keeps the page up until Ctrl-C
(or SIGTERM) and stops the server; `live.close()` stops it at once (an interrupted run).

Loopback (127.0.0.1, localhost, ::1) is the default and needs no token. Any other
address gets a fresh random token, printed once in the address; every request must carry
it (`osdag.live.server.Guard`).
"""

from __future__ import annotations

import secrets
import signal
import socket
import sys
import threading
import time
from typing import Any, TextIO

from osdag.errors import OsdagError
from osdag.model import Plan
from osdag.run.events import Feed

__all__ = ["DEFAULT_ADDRESS", "parse_address", "LiveServer", "Live", "open_live"]

DEFAULT_ADDRESS = "127.0.0.1:8765"


def parse_address(text: str) -> tuple[str, int]:
    """`HOST:PORT`, `HOST`, `:PORT` or `PORT` → (host, port); `[::1]:80` for IPv6.

    >>> parse_address("127.0.0.1:0"), parse_address("8000"), parse_address("[::1]:9")
    (('127.0.0.1', 0), ('127.0.0.1', 8000), ('::1', 9))
    """
    host, port = DEFAULT_ADDRESS.rsplit(":", 1)
    t = text.strip()
    if t.startswith("["):
        end = t.find("]")
        if end < 0:
            raise ValueError(f"{text!r}: an IPv6 address goes in brackets, e.g. [::1]:8765")
        host, rest = t[1:end], t[end + 1:]
        if rest:
            if not rest.startswith(":"):
                raise ValueError(f"{text!r}: expected [HOST]:PORT")
            port = rest[1:]
    elif t.isdigit():
        port = t
    elif t.count(":") == 1:
        h, port = t.split(":")
        host = h or host
    elif ":" in t:
        raise ValueError(f"{text!r}: an IPv6 address goes in brackets, e.g. [::1]:8765")
    elif t:
        host = t
    if not str(port).isdigit() or not 0 <= int(port) <= 65535:
        raise ValueError(f"{text!r}: the port must be a number from 0 to 65535")
    return host, int(port)


class LiveServer:
    """The web app of `feed` served on (host, port) by uvicorn in a background thread."""

    def __init__(self, feed: Feed, host: str = "127.0.0.1", port: int = 8765, token: str | None = None):
        from osdag.live.server import create_app, is_loopback_host

        if token is None and not is_loopback_host(host):
            token = secrets.token_urlsafe(18)
        self.feed, self.host, self.token = feed, host, token
        self.sock = self._bind(host, port)
        self.port = self.sock.getsockname()[1]
        self.app = create_app(feed, token=token, host=host, port=self.port)
        self._server: Any = None
        self._thread: threading.Thread | None = None

    @staticmethod
    def _bind(host: str, port: int) -> socket.socket:
        try:
            infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
        except socket.gaierror as e:
            raise OsdagError(f"--serve: cannot resolve {host!r}: {e.strerror or e}") from None
        fam, _t, _p, _c, addr = infos[0]
        sock = socket.socket(fam, socket.SOCK_STREAM)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind(addr)
            sock.listen(64)
        except OSError as e:
            sock.close()
            hint = " (another program listens there: choose another port, or :0 for any free one)" \
                if e.errno in (98, 48) else ""
            raise OsdagError(f"--serve: cannot listen on {host}:{port}: {e.strerror or e}{hint}") from None
        sock.set_inheritable(True)
        return sock

    @property
    def url(self) -> str:
        """The run page's address (with the token, when there is one)."""
        host = self.host
        if host in ("0.0.0.0", "::", ""):
            host = socket.gethostname()
        if ":" in host:
            host = f"[{host}]"
        return f"http://{host}:{self.port}/" + (f"?token={self.token}" if self.token else "")

    def worker_url(self, robot: str) -> str:
        from urllib.parse import quote

        base, _, q = self.url.partition("?")
        return f"{base}worker/{quote(robot)}" + (f"?{q}" if q else "")

    def start(self, timeout: float = 15.0) -> "LiveServer":
        import uvicorn

        config = uvicorn.Config(self.app, log_level="warning", access_log=False, lifespan="on",
                                http="h11", ws="none", loop="asyncio", timeout_graceful_shutdown=1)
        self._server = uvicorn.Server(config)
        self._thread = threading.Thread(target=self._server.run, kwargs={"sockets": [self.sock]},
                                        name="osdag-live", daemon=True)
        self._thread.start()
        t0 = time.monotonic()
        while not self._server.started:
            if not self._thread.is_alive() or time.monotonic() - t0 > timeout:
                raise OsdagError(f"--serve: the web server did not start on {self.host}:{self.port}")
            time.sleep(0.02)
        return self

    def stop(self) -> None:
        """Close every page's event stream and stop the server (waits a few seconds)."""
        if self._server is not None:
            self.app.wake.close()
            self._server.should_exit = True
            if self._thread is not None:
                self._thread.join(timeout=5)
            self._server = None
        try:
            self.sock.close()
        except OSError:
            pass

    def __enter__(self) -> "LiveServer":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


class Live:
    """A live view opened for one run: the feed, the server, the people's hooks."""

    def __init__(self, plan: Plan, server: LiveServer, tell: TextIO):
        from osdag.run.human import FeedHumans

        self.plan, self.server, self.feed, self.tell = plan, server, server.feed, tell
        #: the people's hooks (`on_start`, `outcome`), answered on their worker pages;
        #: None when the scene has no `kind: human` robot
        self.people = None
        if self.feed.humans:
            base = self.server.url.partition("?")[0]
            self.people = FeedHumans(plan, self.feed, tell, where=base + "worker/")

    def finish(self, result: dict[str, Any]) -> None:
        self.feed.finish(result)

    def linger(self) -> None:
        """Keep the page up until Ctrl-C or SIGTERM (in the main thread)."""
        self.tell.write(f"the run is over; the live view stays at {self.server.url} — press Ctrl-C to stop\n")
        self.tell.flush()
        old = None
        if threading.current_thread() is threading.main_thread():
            def on_term(signum, frame):
                raise KeyboardInterrupt
            old = signal.signal(signal.SIGTERM, on_term)
        try:
            while True:
                time.sleep(0.5)
        except KeyboardInterrupt:
            pass
        finally:
            if old is not None:
                signal.signal(signal.SIGTERM, old)

    def close(self) -> None:
        self.feed.stop()
        self.server.stop()

    def end(self, result: dict[str, Any]) -> None:
        """Show the final figures, keep the page up until Ctrl-C, stop the server."""
        try:
            self.finish(result)
            self.linger()
        finally:
            self.close()


def open_live(plan: Plan, address: str, *, mode: str, policy: str, speed: float | None = None,
              tell: TextIO | None = None) -> Live:
    """Start the live view of a run of `plan` at `address` and print where it is."""
    from osdag.policies.bounds import best_bound

    try:
        host, port = parse_address(address)
    except ValueError as e:
        raise OsdagError(f"--serve: {e}") from None
    tell = tell if tell is not None else sys.stderr
    try:
        lb = best_bound(plan)
    except Exception:  # noqa: BLE001 — a bound is a nicety; the view works without one
        lb = None
    feed = Feed(plan, mode=mode, policy=policy, speed=speed, lower_bound=lb)
    try:
        server = LiveServer(feed, host, port).start()
    except ImportError as e:
        raise OsdagError(f"--serve needs the web extra (pip install 'osdag[web]'): "
                         f"{e.name or e} is missing") from None
    tell.write(f"live view: {server.url}\n")
    for h in feed.humans:
        tell.write(f"  worker page for {h}: {server.worker_url(h)}\n")
    if server.token:
        tell.write("  (not loopback: every request needs this token; keep the address private)\n")
    tell.flush()
    return Live(plan, server, tell)
