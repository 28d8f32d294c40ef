"""The `openai` backend: any OpenAI-compatible endpoint over HTTP, bounded.

The official `openai` client does the talking; OSDAG gives it an HTTP client whose
transport bounds what a server that misbehaves can cost:

* **time** — `--timeout` bounds the whole answer (the model list, every structured-output
  rung, the headers and the body), not each read: a server that drips a byte a second is
  cut off at the deadline (the request runs in a worker thread the caller stops waiting
  for, and the body is checked against the deadline as it arrives);
* **size** — the body is inflated by OSDAG, not by the HTTP library, and refused once it
  passes `MAX_ANSWER_BYTES` while inflating (a 1 MB gzip that would inflate to 1 GB costs
  a few MB); only `gzip`, `deflate` and plain bodies are accepted;
* **shape** — a body cut short, not JSON, or nested past the parser is "the model's
  answer was ..." (an `LLMError`, exit 1, nothing written), never a traceback.
"""

from __future__ import annotations

import os
import time
import zlib
from typing import Any

from osdag.files.limits import MAX_ANSWER_BYTES
from osdag.llm.backends import Backend, LLMError, Reply
from osdag.llm.deadline import within

__all__ = ["OpenAIBackend", "MAX_ANSWER_BYTES"]


class AnswerTooBig(Exception):
    """The body passed MAX_ANSWER_BYTES (once inflated)."""


class AnswerEncoding(Exception):
    """The body came in an encoding OSDAG does not inflate."""


def _bounded_client(deadline: float):
    """An httpx2 client (the openai client's HTTP library) whose responses are inflated
    by `_Bounded` streams: refused past MAX_ANSWER_BYTES, cut off at `deadline`."""
    import httpx2

    class Stream(httpx2.SyncByteStream):
        def __init__(self, inner, encoding: str):
            self.inner, self.encoding = inner, encoding

        def __iter__(self):
            inflate = None
            if self.encoding in ("gzip", "x-gzip"):
                inflate = zlib.decompressobj(16 + zlib.MAX_WBITS)
            elif self.encoding == "deflate":
                inflate = zlib.decompressobj(zlib.MAX_WBITS | 32)  # zlib or gzip header
            total = 0
            for chunk in self.inner:
                if time.monotonic() > deadline:
                    raise httpx2.ReadTimeout("the answer did not arrive within the timeout")
                pieces = [chunk]
                if inflate is not None:
                    pieces, data = [], chunk
                    while data:
                        try:
                            out = inflate.decompress(data, MAX_ANSWER_BYTES - total + 1)
                        except zlib.error as e:
                            raise httpx2.DecodingError(f"the {self.encoding} body is damaged: {e}") from None
                        pieces.append(out)
                        total += len(out)
                        if total > MAX_ANSWER_BYTES:
                            raise AnswerTooBig()
                        data = inflate.unconsumed_tail
                else:
                    total += len(chunk)
                    if total > MAX_ANSWER_BYTES:
                        raise AnswerTooBig()
                for out in pieces:
                    if out:
                        yield out

        def close(self) -> None:
            self.inner.close()

    class Transport(httpx2.HTTPTransport):
        def handle_request(self, request):
            resp = super().handle_request(request)
            encoding = resp.headers.get("content-encoding", "identity").strip().lower()
            if encoding not in ("identity", "", "gzip", "x-gzip", "deflate"):
                resp.close()
                raise AnswerEncoding(encoding)
            headers = [(k, v) for k, v in resp.headers.raw
                       if k.lower() not in (b"content-encoding", b"content-length")]
            return httpx2.Response(resp.status_code, headers=headers,
                                   stream=Stream(resp.stream, encoding), extensions=resp.extensions)

    return httpx2.Client(transport=Transport(), headers={"accept-encoding": "gzip, deflate"})


def _cause(e: BaseException | None, kind: type) -> BaseException | None:
    """`e` or the first exception of `kind` in its chain of causes."""
    seen = 0
    while e is not None and seen < 8:
        if isinstance(e, kind):
            return e
        e, seen = e.__cause__ or e.__context__, seen + 1
    return None


class OpenAIBackend(Backend):
    """An OpenAI-compatible endpoint. Structured output is negotiated per endpoint
    (`structured.negotiate`: json_schema strict, json_schema, json_object with the
    schema, the prompt alone) and the rung the last answer came on is
    `structured_output`; the model name is checked once per process against the
    server's model list, where it has one (llama-cpp-python's server answers any name
    with the model it has)."""

    name = "openai"

    def __init__(self, model: str, *, base_url: str | None = None, api_key: str | None = None,
                 max_tokens: int | None = None, **kw):
        super().__init__(model, **kw)
        self.base_url = base_url or os.environ.get("OPENAI_BASE_URL")
        self.api_key = api_key or os.environ.get("OPENAI_API_KEY") or "none"
        self.max_tokens = max_tokens
        self.structured_output: str | None = None

    def _complete(self, messages, schema, grammar) -> Reply:
        try:
            import openai
        except ImportError:
            raise LLMError("the openai backend needs the `openai` package (pip install 'osdag[llm]')") from None
        from . import structured

        where = self.base_url or "the OpenAI API"
        deadline = time.monotonic() + self.timeout
        client = openai.OpenAI(base_url=self.base_url, api_key=self.api_key,
                               timeout=self.timeout, max_retries=0, http_client=_bounded_client(deadline))
        limit = {"max_tokens": self.max_tokens} if self.max_tokens else {}

        def send(response_format):
            fmt = {"response_format": response_format} if response_format is not None else {}
            return client.chat.completions.create(model=self.model, messages=messages,
                                                  temperature=self.temperature, seed=self.seed,
                                                  **limit, **fmt)

        def refused(e: Exception) -> bool:
            return isinstance(e, openai.APIStatusError) and structured.is_refusal(e.status_code, e.message)

        def ask():
            self._check_model(client, where)
            if schema is None:
                return send(None), None
            return structured.negotiate(f"{str(client.base_url).rstrip('/')} {self.model}",
                                        schema, send, refused)

        try:
            r, self.structured_output = within(self.timeout, where, ask)
        except LLMError:
            client.close()
            raise
        except (AnswerTooBig, AnswerEncoding, openai.APIConnectionError, ValueError, RecursionError) as e:
            why = self._bad_body(e, where)
            if why is None:
                if isinstance(e, openai.APITimeoutError):
                    raise LLMError(f"{where} did not answer within {self.timeout:g} s") from None
                if _never_connected(e):
                    raise LLMError(f"cannot reach {where} (set OPENAI_BASE_URL to the server's /v1 address)") from None
                raise LLMError(f"{where} closed the connection before it answered (did the server "
                               f"stop or crash?)") from None
            raise LLMError(why) from None
        except openai.NotFoundError:
            raise LLMError(f"{where} has no model {self.model!r}") from None
        except openai.AuthenticationError:
            raise LLMError(f"{where} refused the key (set OPENAI_API_KEY)") from None
        except openai.APIStatusError as e:
            raise LLMError(f"{where} answered {e.status_code}: {_short(e.message)}") from None
        except openai.OpenAIError as e:
            raise LLMError(f"talking to {where} failed: {_short(str(e))}") from None
        try:
            choice = r.choices[0]
            text = choice.message.content or ""
        except (AttributeError, IndexError, TypeError):
            raise LLMError(f"{where} sent a reply with no message in it") from None
        usage = getattr(r, "usage", None)
        reply = Reply(text, 0.0, getattr(usage, "prompt_tokens", None),
                      getattr(usage, "completion_tokens", None))
        if getattr(choice, "finish_reason", None) == "length":
            limit_said = f"max_tokens {self.max_tokens}" if self.max_tokens else "the server's"
            reply.error = (f"the answer was cut off at the token limit ({limit_said}) before it "
                           f"was complete: write a shorter answer")
        return reply

    @staticmethod
    def _bad_body(e: BaseException, where: str) -> str | None:
        """What was wrong with a body the server sent, in words; None when `e` is not
        about the body (a timeout, a connection that failed)."""
        if _cause(e, AnswerTooBig):
            return (f"the model's answer was over {MAX_ANSWER_BYTES:,} bytes (once inflated); "
                    f"{where} sent more than any plan needs: refused while reading")
        enc = _cause(e, AnswerEncoding)
        if enc:
            return f"the model's answer was sent in the encoding {str(enc)[:40]!r}, which OSDAG does not read"
        if _cause(e, RecursionError):
            return f"the model's answer was nested too deeply to read ({where})"
        if isinstance(e, ValueError) or _cause(e, ValueError):  # json's JSONDecodeError included
            import httpx2

            if _cause(e, httpx2.DecodingError):
                return f"the model's answer was a damaged compressed body ({where})"
            return (f"the model's answer was not complete JSON: {where} sent HTTP 200 with a body "
                    f"cut short or garbled")
        return None

    def _check_model(self, client, where: str) -> None:
        """Refuse a model the server's list (`GET /models`) does not name; a server
        without a list is asked anyway."""
        import openai

        key = (str(client.base_url), self.model)
        if key in _MODELS_SEEN:
            return
        try:
            ids = [m.id for m in client.models.list()]
        except (openai.APIConnectionError, openai.AuthenticationError):  # (timeouts included)
            raise
        except openai.OpenAIError:  # no list here, or not one the client can read
            ids = []
        names = {self.model, f"{self.model}:latest", f"models/{self.model}"}
        if ids and not names & set(ids):
            shown = ", ".join(ids[:8]) + (" …" if len(ids) > 8 else "")
            raise LLMError(f"{where} has no model {self.model!r} (it serves: {shown})")
        _MODELS_SEEN.add(key)


_MODELS_SEEN: set[tuple[str, str]] = set()  # (base URL, model) checked against /models


def _never_connected(e: BaseException) -> bool:
    """Whether a connection error happened before any connection was made (refused,
    no such host), as opposed to one dropped while waiting for the answer. By class
    name: the openai client's HTTP library differs between its versions."""
    seen = 0
    while e is not None and seen < 8:
        if isinstance(e, ConnectionRefusedError) or any(
                c.__name__ in ("ConnectError", "ConnectionRefusedError", "gaierror") for c in type(e).__mro__):
            return True
        e, seen = e.__cause__ or e.__context__, seen + 1
    return False


def _short(s: str, n: int = 200) -> str:
    s = " ".join(str(s).split())
    return s if len(s) <= n else s[:n] + " …"
