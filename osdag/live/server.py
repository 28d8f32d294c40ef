"""The live view's web app: two pages, a state feed, one way to answer.

Routes (every GET only reads; the one POST is the only thing that changes state):

* `GET /` — the run page; `GET /worker/ROBOT_ID` — a person's page; `GET /static/...`;
* `GET /api/state` — the feed's snapshot (JSON); `GET /api/events` — the same snapshot
  as server-sent events, sent again whenever it changes (changes that come faster than a
  page reads are merged: a page always gets the latest state, never a backlog);
* `GET /api/result.json` — the final `--json` object (404 until the run is over);
  `GET /api/frame.png` — the latest rendered physics frame (404 when there is none);
* `POST /api/answer` — a person's answer, JSON `{robot, task, attempt, verdict, reason}`:
  200 (recorded, or the same answer already kept: nothing happens twice), 409 (a stale
  page: not that person's current task and attempt, or answered otherwise), 400 / 415.

* `POST /api/withdraw` — JSON `{robot, task, attempt}`: take back an early answer the run
  has not booked yet (200), 409 when it is booked or there is none.

Security (`Guard`): served on loopback without a token, every request must name one of
the hosts the server was started for, with its port — `127.0.0.1:PORT`, `localhost:PORT`,
`[::1]:PORT` and the bound address (Starlette's TrustedHostMiddleware rule) — which
defeats DNS rebinding (`Host: 127.0.0.1.evil.example` is refused); served elsewhere,
every request needs the token printed at start — as `Authorization: Bearer TOKEN`,
`X-OSDAG-Token`, or `?token=TOKEN` on a page, which then sets an HttpOnly
SameSite=Strict cookie. A POST must be `application/json` from the page's own origin
(`Origin` one of the same hosts, `Sec-Fetch-Site`), so no other site can post an answer,
and at most MAX_BODY bytes (by Content-Length, and counted while it is read: 413). The
pages load only their own files (a strict Content-Security-Policy; no CDN, no network).
"""

from __future__ import annotations

import asyncio
import hashlib
import hmac
import json
from importlib import resources
from typing import Any
from urllib.parse import parse_qsl, urlencode

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, PlainTextResponse, Response, StreamingResponse
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from osdag.run.events import Conflict, Feed, Stale

__all__ = ["create_app", "is_loopback_host", "allowed_hosts", "LOOPBACK_NAMES", "MAX_BODY"]

LOOPBACK_NAMES = {"localhost", "127.0.0.1", "::1"}
#: bytes of one POST body (an answer is a few hundred): larger is refused with 413,
#: by its Content-Length before it is read and by counting while it is read
MAX_BODY = 65_536
#: seconds between keep-alive comments on an idle event stream
KEEPALIVE = 15.0
SECURITY_HEADERS = [
    (b"content-security-policy", b"default-src 'self'; img-src 'self' data:; style-src 'self'; "
     b"script-src 'self'; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'self'"),
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
    (b"x-frame-options", b"DENY"),
]


def is_loopback_host(host: str) -> bool:
    """`host` (a name or address, without port) is this machine's loopback: `localhost`,
    `::1` or an address in 127.0.0.0/8 — a name merely starting with `127.` is not."""
    import ipaddress

    h = host.strip("[]").lower()
    if h == "localhost":
        return True
    try:
        return ipaddress.ip_address(h).is_loopback
    except ValueError:
        return False


def allowed_hosts(host: str = "127.0.0.1", port: int = 8765) -> frozenset[str]:
    """The Host headers a loopback live view on (host, port) answers: each loopback name
    and the bound address, with the port (and also without it on port 80).

    >>> sorted(allowed_hosts("127.0.0.1", 9))
    ['127.0.0.1:9', '[::1]:9', 'localhost:9']
    """
    names = set(LOOPBACK_NAMES) | ({host.strip("[]").lower()} if host else set())
    out = set()
    for n in names:
        h = f"[{n}]" if ":" in n else n
        out.add(f"{h}:{port}")
        if port == 80:
            out.add(h)
    return frozenset(out)


def _static():
    return resources.files("osdag.live") / "static"


def _page(name: str) -> str:
    return (_static() / name).read_text(encoding="utf-8")


class _Wake:
    """Wakes every open event stream (in the server's loop) when the feed changes."""

    def __init__(self) -> None:
        self.loop: asyncio.AbstractEventLoop | None = None
        self.event: asyncio.Event | None = None
        self.closing = False

    def bind(self) -> None:
        self.loop = asyncio.get_running_loop()
        self.event = asyncio.Event()

    def _set(self) -> None:
        if self.event is not None:
            self.event.set()
            self.event = asyncio.Event()

    def notify(self) -> None:  # from the publisher's thread
        loop = self.loop
        if loop is not None and not loop.is_closed():
            try:
                loop.call_soon_threadsafe(self._set)
            except RuntimeError:  # the loop closed meanwhile
                pass

    def close(self) -> None:  # from any thread: end every stream
        self.closing = True
        self.notify()


class Guard:
    """ASGI middleware: host check or token, same-origin JSON POSTs, security headers."""

    def __init__(self, app, token: str | None, hosts: frozenset[str] | None = None):
        self.app = app
        self.token = token
        self.hosts = hosts if hosts is not None else allowed_hosts()
        self.cookie = "osdag_" + hashlib.sha256(token.encode()).hexdigest()[:10] if token else None

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        req = Request(scope)
        method = scope["method"]
        host = req.headers.get("host", "")

        async def send_secure(message):
            if message["type"] == "http.response.start":
                message.setdefault("headers", [])
                message["headers"] = list(message["headers"]) + SECURITY_HEADERS
            await send(message)

        if self.token is None:
            if host.lower() not in self.hosts:
                r = PlainTextResponse(f"this live view serves only its loopback address "
                                      f"({', '.join(sorted(self.hosts))}), not {host[:80]!r}",
                                      status_code=403)
                return await r(scope, receive, send_secure)
        else:
            ok, via_query = self._token(req, method)
            if not ok:
                r = PlainTextResponse("this live view needs its token: open the address printed "
                                      "when it started (…/?token=…)", status_code=401)
                return await r(scope, receive, send_secure)
            if via_query and method == "GET" and "text/html" in req.headers.get("accept", ""):
                # a page opened with ?token=: keep it in a cookie, take it out of the address
                q = [(k, v) for k, v in parse_qsl(scope.get("query_string", b"").decode()) if k != "token"]
                r = Response(status_code=303, headers={
                    "location": scope["path"] + ("?" + urlencode(q) if q else "")})
                r.set_cookie(self.cookie, self.token, httponly=True, samesite="strict", path="/")
                return await r(scope, receive, send_secure)
        if method not in ("GET", "HEAD"):
            why = self._cross_site(req, host)
            if why:
                return await PlainTextResponse(why, status_code=403)(scope, receive, send_secure)
            body = await _read_body(req, receive)
            if body is None:
                r = JSONResponse({"ok": False, "error": f"the body is over {MAX_BODY:,} bytes; refused"},
                                 status_code=413, headers={"connection": "close"})
                return await r(scope, receive, send_secure)
            receive = _replay(body, receive)
        return await self.app(scope, receive, send_secure)

    def _token(self, req: Request, method: str) -> tuple[bool, bool]:
        """(the request carries the token, it came in the query string)."""
        def same(x: str | None) -> bool:
            return bool(x) and hmac.compare_digest(x.encode(), self.token.encode())

        auth = req.headers.get("authorization", "")
        if auth.lower().startswith("bearer ") and same(auth[7:].strip()):
            return True, False
        if same(req.headers.get("x-osdag-token")) or same(req.cookies.get(self.cookie)):
            return True, False
        if method in ("GET", "HEAD") and same(req.query_params.get("token")):
            return True, True
        return False, False

    def _cross_site(self, req: Request, host: str) -> str | None:
        """Why a state-changing request is refused as possibly cross-site, or None."""
        ctype = req.headers.get("content-type", "").split(";")[0].strip().lower()
        if ctype != "application/json":
            return "a POST here must be application/json"
        site = req.headers.get("sec-fetch-site")
        if site is not None and site not in ("same-origin", "none"):
            return f"cross-site request refused (Sec-Fetch-Site: {site})"
        origin = req.headers.get("origin")
        if origin is not None:
            scheme, _, o_host = origin.lower().partition("://")
            ok = scheme in ("http", "https") and (
                o_host == host.lower() if self.token is not None else o_host in self.hosts)
            if not ok:
                return f"cross-origin request refused (Origin {origin[:80]!r} is not this live view)"
        return None


async def _read_body(req: Request, receive) -> bytes | None:
    """The request's body, or None once it is over MAX_BODY (by Content-Length, or while
    it arrives: a chunked or lying sender is cut off at the limit, never buffered whole)."""
    length = req.headers.get("content-length")
    if length is not None:
        if not length.strip().isdigit() or int(length) > MAX_BODY:
            return None
    chunks, size = [], 0
    while True:
        message = await receive()
        if message["type"] != "http.request":  # the client went away
            return b"".join(chunks)
        part = message.get("body", b"")
        size += len(part)
        if size > MAX_BODY:
            return None
        chunks.append(part)
        if not message.get("more_body", False):
            return b"".join(chunks)


def _replay(body: bytes, receive):
    """An ASGI `receive` that hands the app the body already read, then listens on."""
    sent = False

    async def again():
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        return await receive()
    return again


def _no_constant(name: str):
    raise ValueError(f"{name} is not a number JSON allows")


def parse_body(raw: bytes) -> dict[str, Any]:
    """A POST body as a JSON object; ValueError (the reason, for a 400) otherwise: not
    UTF-8, not JSON, NaN/Infinity, nested deeper than an answer ever is, not an object."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ValueError("the body is not UTF-8 text") from None
    try:
        body = json.loads(text, parse_constant=_no_constant)
    except RecursionError:
        raise ValueError("the body nests lists or objects too deeply (an answer is one flat object)") from None
    except ValueError as e:
        why = str(e) if "JSON allows" in str(e) else "the body is not JSON"
        raise ValueError(why) from None
    if not isinstance(body, dict):
        raise ValueError("the body must be a JSON object")
    return body


def _whole(body: dict[str, Any], key: str) -> int:
    """`body[key]` as a whole number (an integer, or a float that is one); else ValueError."""
    v = body[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (isinstance(v, float) and not v.is_integer()):
        raise ValueError(key)
    if abs(v) > 2**53:
        raise ValueError(key)
    return int(v)


def create_app(feed: Feed, *, token: str | None = None, host: str = "127.0.0.1",
               port: int = 8765) -> Starlette:
    """The live view of `feed` served at (host, port): on loopback it answers only the
    hosts of `allowed_hosts(host, port)`; with `token`, every request must carry it."""
    wake = _Wake()

    async def run_page(request: Request) -> Response:
        return HTMLResponse(_page("run.html"), headers={"cache-control": "no-store"})

    async def worker_page(request: Request) -> Response:
        robot = request.path_params["robot"]
        if robot not in feed.humans:
            people = ", ".join(feed.humans) or "none"
            return PlainTextResponse(f"no person {robot!r} in this run (people, kind human: {people})",
                                     status_code=404)
        return HTMLResponse(_page("worker.html"), headers={"cache-control": "no-store"})

    async def state(request: Request) -> Response:
        return JSONResponse(feed.snapshot(), headers={"cache-control": "no-store"})

    async def events(request: Request) -> Response:
        async def stream():
            last = -1
            while not wake.closing:
                ev = wake.event
                if feed.version != last:
                    snap = feed.snapshot()
                    last = snap["version"]
                    yield f"id: {last}\nevent: state\ndata: {json.dumps(snap)}\n\n"
                    continue
                try:
                    await asyncio.wait_for(ev.wait(), KEEPALIVE) if ev is not None else \
                        await asyncio.sleep(0.2)
                except asyncio.TimeoutError:
                    yield ": keep-alive\n\n"

        return StreamingResponse(stream(), media_type="text/event-stream",
                                 headers={"cache-control": "no-store", "x-accel-buffering": "no"})

    async def result(request: Request) -> Response:
        if feed.result is None:
            return PlainTextResponse("the run is not over yet", status_code=404)
        return JSONResponse(feed.result, headers={"cache-control": "no-store"})

    async def frame(request: Request) -> Response:
        png = feed.png
        if png is None:
            return PlainTextResponse("no rendered frame (a dry run, or no render device)", status_code=404)
        return Response(png, media_type="image/png", headers={"cache-control": "no-store"})

    def bad(why: str, status: int = 400) -> Response:
        return JSONResponse({"ok": False, "error": why}, status_code=status)

    async def which(request: Request, *keys: str) -> tuple[dict[str, Any], str, int, int]:
        """The body, its robot, task and attempt; ValueError with the reason otherwise."""
        body = parse_body(await request.body())
        need = ("robot", "task", "attempt") + keys
        try:
            if not isinstance(body["robot"], str) or any(not isinstance(body[k], str) for k in keys):
                raise ValueError
            return body, body["robot"], _whole(body, "task"), _whole(body, "attempt")
        except (KeyError, ValueError):
            raise ValueError(f"needs {', '.join(need[:-1])} and {need[-1]} "
                             "(robot and verdict text, task and attempt whole numbers)") from None

    async def answer(request: Request) -> Response:
        try:
            body, robot, task, attempt = await which(request, "verdict")
        except ValueError as e:
            return bad(str(e))
        reason = body.get("reason")
        if reason is not None and not isinstance(reason, str):
            return bad("reason must be text")
        try:
            new, kept = feed.answer(robot, task, attempt, body["verdict"], reason)
        except ValueError as e:
            return bad(str(e))
        except (Stale, Conflict) as e:
            return bad(str(e), 409)
        return JSONResponse({"ok": True, "recorded": new, "answer": kept})

    async def withdraw(request: Request) -> Response:
        try:
            _body, robot, task, attempt = await which(request)
        except ValueError as e:
            return bad(str(e))
        try:
            gone = feed.withdraw(robot, task, attempt)
        except Stale as e:
            return bad(str(e), 409)
        return JSONResponse({"ok": True, "withdrawn": gone})

    from contextlib import asynccontextmanager

    @asynccontextmanager
    async def lifespan(app):
        wake.bind()
        feed.listen(wake.notify)
        try:
            yield
        finally:
            feed.unlisten(wake.notify)
            wake.close()

    app = Starlette(routes=[
        Route("/", run_page),
        Route("/worker/{robot}", worker_page),
        Route("/api/state", state),
        Route("/api/events", events),
        Route("/api/result.json", result),
        Route("/api/frame.png", frame),
        Route("/api/answer", answer, methods=["POST"]),
        Route("/api/withdraw", withdraw, methods=["POST"]),
        Mount("/static", StaticFiles(directory=str(_static()))),
    ], lifespan=lifespan)
    guard = Guard(app, token, allowed_hosts(host, port))
    guard.wake, guard.feed = wake, feed  # for the session that runs it (osdag.live.session)
    return guard  # type: ignore[return-value]
