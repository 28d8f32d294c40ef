"""The embedded model itself: one llama.cpp model, loaded once, and what can be asked of it.

`LlamaSession(path, n_ctx, threads, seed)` loads a GGUF file with llama-cpp-python; its
public methods are the operations the `llamacpp` backend runs. The backend does not call
them in its own process: it runs the session in a worker process (`worker.py`), so a
native crash costs a clean error, not the program. Every argument and result is plain
data (lists, dicts, strings, numbers) that pickles.

To give the planner a new model operation (say, scoring continuations by
log-likelihood), add a method here and call it from the backend with
`backend.call("name", ...)`; the worker host needs no change.

Model parameters: llama.cpp's *extra buffer types* (weights repacked for AMX tiles or
for wider SIMD kernels) are turned off. On CPUs that report AMX but fault when it is
used (seen here: a general protection fault in `ggml_backend_amx_mul_mat`), they crash
the process at the first matrix product; off, every CPU runs the plain CPU kernels.
llama-cpp-python 0.3.x has no `Llama(...)` argument for this (unknown keyword
arguments are silently ignored), so the switch is set in the model parameters the
constructor builds, and read back afterwards to be sure it took (`info()["extra_bufts"]`);
a version whose parameters have no such field runs with llama.cpp's defaults.
"""

from __future__ import annotations

import os
import time
from typing import Any

__all__ = ["LlamaSession", "LlamaFailure", "load_llama", "extra_bufts_switch"]


class LlamaFailure(RuntimeError):
    """llama.cpp refused something (a file, a grammar, a request): one sentence for users."""


def extra_bufts_switch(llama_cpp) -> str | None:
    """How this llama-cpp-python lets the caller turn extra buffer types off:
    "argument" (a named `use_extra_bufts` parameter of `Llama`), "params" (a field of
    the `llama_model_params` structure the constructor fills), or None (neither: the
    bundled llama.cpp predates the switch)."""
    import inspect

    try:
        if "use_extra_bufts" in inspect.signature(llama_cpp.Llama.__init__).parameters:
            return "argument"
    except (TypeError, ValueError):
        pass
    low = getattr(llama_cpp, "llama_cpp", None)
    params = getattr(low, "llama_model_params", None)
    fields = {f[0] for f in getattr(params, "_fields_", ())}
    if "use_extra_bufts" in fields and callable(getattr(low, "llama_model_default_params", None)):
        return "params"
    return None


def load_llama(path: str, *, n_ctx: int, threads: int, seed: int, extra_bufts: bool = False):
    """A `llama_cpp.Llama` for the GGUF file `path`, with extra buffer types off unless
    `extra_bufts`; raises LlamaFailure when llama.cpp cannot load it."""
    import llama_cpp

    kw: dict[str, Any] = dict(model_path=str(path), n_ctx=n_ctx, n_threads=threads,
                              verbose=False, seed=seed)
    how = extra_bufts_switch(llama_cpp)
    low = llama_cpp.llama_cpp
    original = low.llama_model_default_params
    if how == "argument":
        kw["use_extra_bufts"] = extra_bufts
    elif how == "params":
        def default_params():
            p = original()
            p.use_extra_bufts = extra_bufts
            return p

        low.llama_model_default_params = default_params
    try:
        return llama_cpp.Llama(**kw)
    except (ValueError, RuntimeError) as e:
        raise LlamaFailure(f"llama.cpp cannot load {path}: {e}") from None
    finally:
        low.llama_model_default_params = original


class LlamaSession:
    """One loaded model; each public method is an operation the worker runs."""

    def __init__(self, path: str, n_ctx: int = 4096, threads: int = 1, seed: int = 0,
                 extra_bufts: bool = False):
        t0 = time.perf_counter()
        self.llm = load_llama(path, n_ctx=n_ctx, threads=threads, seed=seed, extra_bufts=extra_bufts)
        self.load_seconds = time.perf_counter() - t0
        self.path = str(path)
        self._decoder_checked = False

    def info(self) -> dict[str, Any]:
        """What was loaded, and how: versions, the extra-buffer-types switch as read
        back from the model parameters (None: this version has none), load time."""
        import llama_cpp

        params = getattr(self.llm, "model_params", None)
        return {"path": self.path, "pid": os.getpid(),
                "llama_cpp": getattr(llama_cpp, "__version__", "?"),
                "extra_bufts": getattr(params, "use_extra_bufts", None),
                "n_ctx": self.llm.n_ctx(), "n_vocab": self.llm.n_vocab(),
                "load_seconds": round(self.load_seconds, 3)}

    # -- operations ----------------------------------------------------------------------

    def chat_tokens(self, messages: list[dict]) -> list[int]:
        """The conversation as prompt tokens, ending where the model's turn begins."""
        llm = self.llm
        template = (llm.metadata or {}).get("tokenizer.chat_template")
        arch = (llm.metadata or {}).get("general.architecture", "")
        if template:
            from llama_cpp.llama_chat_format import Jinja2ChatFormatter

            eos = llm.detokenize([llm.token_eos()], special=True).decode("utf-8", "replace")
            bos = llm.detokenize([llm.token_bos()], special=True).decode("utf-8", "replace")
            text = Jinja2ChatFormatter(template, eos, bos)(messages=messages).prompt
            return llm.tokenize(text.encode("utf-8"), add_bos=not text.startswith(bos), special=True)
        msgs = list(messages)
        if arch.startswith("gemma"):
            # Gemma's turns; it has no system role, so the system text leads the first user turn
            if msgs and msgs[0]["role"] == "system" and len(msgs) > 1:
                msgs = [{"role": "user", "content": msgs[0]["content"] + "\n\n" + msgs[1]["content"]}] + msgs[2:]
            text = "".join(
                f"<start_of_turn>{'model' if m['role'] == 'assistant' else 'user'}\n{m['content']}<end_of_turn>\n"
                for m in msgs) + "<start_of_turn>model\n"
        else:  # ChatML, which most instruction-tuned GGUFs without a template follow
            text = "".join(f"<|im_start|>{m['role']}\n{m['content']}<|im_end|>\n" for m in msgs)
            text += "<|im_start|>assistant\n"
        return llm.tokenize(text.encode("utf-8"), add_bos=True, special=True)

    def count_tokens(self, text: str) -> int:
        return len(self.llm.tokenize(text.encode("utf-8"), add_bos=False))

    def score(self, messages: list[dict] | None, prefix: str, options: list[str]) -> list[float]:
        """The log-likelihood (natural log, summed over tokens) of each option as the
        continuation of `prefix` in the model's turn after `messages` (None: `prefix`
        is raw text after the start-of-text token). Plain data in and out. The model's
        state for the longest prefix it already read is kept, so questions that share
        a prompt read it once."""
        import numpy as np

        from osdag.llm.decode import check_llama

        llm = self.llm
        try:
            check_llama(llm)  # the internals read below
        except Exception as e:  # noqa: BLE001 — UnsupportedLlama: said as the backend's error
            raise LlamaFailure(str(e)) from None
        base = self.chat_tokens(messages) if messages else [llm.token_bos()]
        if prefix:
            base = base + llm.tokenize(prefix.encode("utf-8"), add_bos=False, special=False)
        if len(base) + 64 > llm.n_ctx():
            raise LlamaFailure(f"the question has {len(base)} tokens, more than the context of {llm.n_ctx()}")
        first = self._logits_after(base)
        out = []
        for opt in options:
            toks = llm.tokenize(opt.encode("utf-8"), add_bos=False, special=False)
            if not toks:
                out.append(0.0)
                continue
            rows = [first] + (self._logits_of(len(base), toks[:-1]) if len(toks) > 1 else [])
            lp = 0.0
            for row, t in zip(rows, toks):
                m = float(row.max())
                lp += float(row[t]) - m - float(np.log(np.exp(row - m).sum()))
            out.append(lp)
        return out

    def _logits_after(self, toks: list[int]):
        """Next-token logits after `toks`, reusing the model's cache of a shared prefix."""
        import numpy as np

        llm = self.llm
        n = llm.n_tokens
        m = min(n, len(toks))
        cur = llm.input_ids[:m]
        diff = np.nonzero(cur != np.asarray(toks[:m], dtype=cur.dtype))[0]
        c = int(diff[0]) if len(diff) else m
        cached = getattr(self, "_last_logits", None)
        if c == len(toks) == n and cached is not None and cached[0] == n:
            return cached[1]
        c = min(c, len(toks) - 1)
        llm.n_tokens = c
        llm.eval(toks[c:])
        row = np.ctypeslib.as_array(llm._ctx.get_logits(), shape=(llm.n_vocab(),)).copy()
        self._last_logits = (llm.n_tokens, row)
        return row

    def _logits_of(self, at: int, toks: list[int]):
        """Logits after each of `toks` placed at position `at` (one batch), leaving the
        model's state at `at` tokens (what follows is overwritten by the next read)."""
        import llama_cpp
        import numpy as np

        llm = self.llm
        llm._ctx.kv_cache_seq_rm(-1, at, -1)
        llm._batch.set_batch(batch=toks, n_past=at, logits_all=True)
        llm._ctx.decode(llm._batch)
        nv = llm.n_vocab()
        rows = [np.ctypeslib.as_array(llama_cpp.llama_get_logits_ith(llm._ctx.ctx, i), shape=(nv,)).copy()
                for i in range(len(toks))]
        llm.n_tokens = at
        return rows

    def check_grammar(self, grammar: str, root: str = "root") -> bool:
        """True when llama.cpp's own parser accepts the GBNF `grammar`; LlamaFailure
        otherwise. (llama-cpp-python 0.3.x keeps a grammar as text until sampling, and a
        grammar llama.cpp cannot parse then puts a null sampler in the chain, which
        crashes: so it is parsed here first, with the public C API.)"""
        import llama_cpp

        low = llama_cpp.llama_cpp
        if not all(hasattr(low, f) for f in ("llama_model_get_vocab", "llama_sampler_init_grammar",
                                             "llama_sampler_free")):
            return True  # an older API: llama-cpp-python parses grammars itself
        vocab = low.llama_model_get_vocab(self.llm.model)
        smpl = low.llama_sampler_init_grammar(vocab, grammar.encode("utf-8"), root.encode("utf-8"))
        if not smpl:
            raise LlamaFailure("llama.cpp rejected the answer grammar (its GBNF parser refused it)")
        low.llama_sampler_free(smpl)
        return True

    def grammar_accepts(self, grammar: str, text: str, root: str = "root") -> bool:
        """Whether llama.cpp's own grammar engine lets the model write `text` under the
        GBNF `grammar` (every token allowed in turn, then the end of text). No decoding:
        each token is offered to the grammar sampler alone. For checking grammars."""
        import ctypes
        import math

        import llama_cpp

        self.check_grammar(grammar, root)
        low = llama_cpp.llama_cpp
        vocab = low.llama_model_get_vocab(self.llm.model)
        eos = low.llama_vocab_eos(vocab)
        smpl = low.llama_sampler_init_grammar(vocab, grammar.encode("utf-8"), root.encode("utf-8"))
        try:
            cell = (low.llama_token_data * 1)()
            for tok in self.llm.tokenize(text.encode("utf-8"), add_bos=False, special=False) + [eos]:
                cell[0].id, cell[0].logit, cell[0].p = tok, 0.0, 0.0
                arr = low.llama_token_data_array(data=cell, size=1, selected=-1, sorted=False)
                low.llama_sampler_apply(smpl, ctypes.byref(arr))
                if math.isinf(cell[0].logit):
                    return False
                if tok != eos:
                    low.llama_sampler_accept(smpl, tok)
            return True
        finally:
            low.llama_sampler_free(smpl)

    def generate(self, prompt: list[int], *, grammar: str | None = None, temperature: float = 0.0,
                 seed: int = 0, max_tokens: int = 768) -> dict[str, Any]:
        """Free generation after `prompt` (tokens), under a GBNF `grammar` when given:
        {"text", "prompt_tokens", "completion_tokens", "seconds"}."""
        import llama_cpp

        kw: dict[str, Any] = {}
        if grammar:
            self.check_grammar(grammar)
            kw["grammar"] = llama_cpp.LlamaGrammar.from_string(grammar, verbose=False)
        t0 = time.perf_counter()
        try:
            r = self.llm.create_completion(prompt=list(prompt), temperature=temperature, seed=seed,
                                           max_tokens=max_tokens, **kw)
        except (ValueError, RuntimeError) as e:
            raise LlamaFailure(f"llama.cpp failed: {' '.join(str(e).split())[:200]}") from None
        usage = r.get("usage") or {}
        return {"text": r["choices"][0].get("text") or "", "prompt_tokens": usage.get("prompt_tokens"),
                "completion_tokens": usage.get("completion_tokens"),
                "seconds": time.perf_counter() - t0}

    def decode(self, prompt: list[int], schema: dict, *, temperature: float = 0.0, seed: int = 0,
               max_tokens: int = 768) -> dict[str, Any]:
        """One JSON answer for `schema` by choice decoding (`decode.py`):
        {"text", "generated", "evaluated", "error"}; `error` says why an answer was cut
        off unfinished (too long), with the text written so far."""
        from osdag.llm.decode import ChoiceDecoder, UnsupportedLlama, check_llama

        if not self._decoder_checked:
            try:
                check_llama(self.llm)
            except UnsupportedLlama as e:
                raise LlamaFailure(str(e)) from None
            self._decoder_checked = True
        dec = ChoiceDecoder(self.llm, temperature=temperature, seed=seed, max_tokens=max_tokens)
        try:
            text = dec.run(list(prompt), schema)
        except ValueError as e:  # too long: a rejected answer, not a broken backend
            return {"text": dec.text, "generated": dec.generated, "evaluated": dec.evaluated,
                    "error": f"the answer was cut off unfinished: {e}"}
        return {"text": text, "generated": dec.generated, "evaluated": dec.evaluated, "error": None}
