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

Security (`Guard`): served on loopback without a token, every request must name a
loopback host (`Host: 127.0.0.1:PORT`, `localhost`, `[::1]`), which defeats DNS
rebinding; served elsewhere, every request needs the token printed at start — as
`Authorization: Bearer TOKEN`, `X-OSDAG-Token`, or `?token=TOKEN` on a page, which then
sets an HttpOnly SameSite=Strict cookie. A POST must be `application/json` from the
page's own origin (`Origin`, `Sec-Fetch-Site`), so no other site can post an answer. The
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

__all__ = ["create_app", "is_loopback_host", "LOOPBACK_NAMES"]

LOOPBACK_NAMES = {"localhost", "127.0.0.1", "::1"}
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
    """`host` (a name or address, without port) is this machine's loopback."""
    h = host.strip("[]").lower()
    return h in LOOPBACK_NAMES or h.startswith("127.")


def _host_name(host_header: str) -> str:
    """The host of a Host header, without its port (`[::1]:80` → `::1`)."""
    h = host_header.strip()
    if h.startswith("["):
        return h[1:h.find("]")] if "]" in h else h
    return h.rsplit(":", 1)[0] if h.count(":") == 1 else h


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

    def __init__(self, app, token: str | None):
        self.app = app
        self.token = token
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
            if not is_loopback_host(_host_name(host)):
                r = PlainTextResponse(f"this live view serves only its loopback address, not {host!r}",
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

    @staticmethod
    def _cross_site(req: Request, host: str) -> str | None:
        """Why a state-changing request is refused as possibly cross-site, or None."""
        ctype = req.headers.get("content-type", "").split(";")[0].strip().lower()
        if ctype != "application/json":
            return "a POST here must be application/json"
        site = req.headers.get("sec-fetch-site")
        if site is not None and site not in ("same-origin", "none"):
            return f"cross-site request refused (Sec-Fetch-Site: {site})"
        origin = req.headers.get("origin")
        if origin is not None and origin not in (f"http://{host}", f"https://{host}"):
            return f"cross-origin request refused (Origin {origin} is not this live view)"
        return None


def create_app(feed: Feed, *, token: str | None = None) -> Starlette:
    """The live view of `feed`. With `token`, every request must carry it (see Guard)."""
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

    async def answer(request: Request) -> Response:
        try:
            body: Any = await request.json()
        except ValueError:
            return JSONResponse({"ok": False, "error": "the body is not JSON"}, status_code=400)
        if not isinstance(body, dict):
            return JSONResponse({"ok": False, "error": "the body must be a JSON object"}, status_code=400)
        try:
            robot = str(body["robot"])
            task, attempt = int(body["task"]), int(body["attempt"])
            verdict = str(body["verdict"])
        except (KeyError, TypeError, ValueError):
            return JSONResponse({"ok": False, "error": "needs robot, task, attempt and verdict"},
                                status_code=400)
        reason = body.get("reason")
        try:
            new, kept = feed.answer(robot, task, attempt, verdict, None if reason is None else str(reason))
        except ValueError as e:
            return JSONResponse({"ok": False, "error": str(e)}, status_code=400)
        except (Stale, Conflict) as e:
            return JSONResponse({"ok": False, "error": str(e)}, status_code=409)
        return JSONResponse({"ok": True, "recorded": new, "answer": kept})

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
        Mount("/static", StaticFiles(directory=str(_static()))),
    ], lifespan=lifespan)
    guard = Guard(app, token)
    guard.wake, guard.feed = wake, feed  # for the session that runs it (osdag.live.session)
    return guard  # type: ignore[return-value]
