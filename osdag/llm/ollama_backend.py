"""The `ollama` backend: the official `ollama` client; the JSON Schema goes in as
`format` (structured outputs); honours `OLLAMA_HOST` (`osdag.llm.backends` has the
settings and the other backends)."""

from __future__ import annotations

import os

from osdag.llm.backends import Backend, LLMError, Reply


def _host_of_ollama() -> str:
    return os.environ.get("OLLAMA_HOST") or "http://127.0.0.1:11434"


class OllamaBackend(Backend):
    name = "ollama"

    def __init__(self, model: str, *, host: str | None = None, **kw):
        super().__init__(model, **kw)
        self.host = host or _host_of_ollama()

    def _complete(self, messages, schema, grammar) -> Reply:
        try:
            import httpx
            import ollama
        except ImportError:
            raise LLMError("the ollama backend needs the `ollama` package (pip install 'osdag[llm]')") from None
        from osdag.llm.decode import public_schema

        from osdag.llm.deadline import within

        client = ollama.Client(host=self.host, timeout=self.timeout)
        try:  # the timeout bounds the whole answer, not each read (a server dripping a byte a second)
            r = within(self.timeout, f"ollama at {self.host}", lambda: client.chat(
                model=self.model,
                messages=messages,
                format=public_schema(schema) if schema is not None else None,
                options={"temperature": self.temperature, "seed": self.seed},
                stream=False,
            ))
        except ollama.ResponseError as e:
            if e.status_code == 404:
                raise LLMError(f"ollama at {self.host} has no model {self.model!r} "
                               f"(pull it with: ollama pull {self.model})") from None
            raise LLMError(f"ollama at {self.host} answered {e.status_code}: {e.error}") from None
        except httpx.TimeoutException:
            raise LLMError(f"ollama at {self.host} did not answer within {self.timeout:g} s") from None
        except (httpx.ConnectError, ConnectionError):
            raise LLMError(f"cannot reach ollama at {self.host}: is `ollama serve` running? "
                           "(set OLLAMA_HOST to its address; or plan with no server: --method read "
                           "reads the instruction with rules, --backend llamacpp runs the embedded model)") from None
        except httpx.HTTPError as e:
            raise LLMError(f"talking to ollama at {self.host} failed: {e}") from None
        msg = r.get("message") or {}
        return Reply(msg.get("content") or "", 0.0, r.get("prompt_eval_count"), r.get("eval_count"))
