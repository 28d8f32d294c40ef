"""The `replay` backend: answers recorded in a JSONL file by an earlier run (`record=`
on any backend), returned in order per prompt: reproducible evaluation with no model
(`osdag.llm.backends` has the settings and the other backends)."""

from __future__ import annotations

import json
from pathlib import Path

from osdag.llm.backends import Backend, LLMError, Reply, score_key


class ReplayBackend(Backend):
    """Answers from a JSONL file written with `record=`: per `key` (the prompt's hash),
    the recorded answers in their order; a key never recorded falls back to the file's
    rows in order."""

    name = "replay"

    def __init__(self, model: str = "replay", *, path: str | Path | None = None, **kw):
        super().__init__(model, **kw)
        if not path:
            raise LLMError("the replay backend needs a recorded file (--replay FILE or OSDAG_LLM_REPLAY)")
        self.path = Path(path)
        from osdag.errors import OsdagError
        from osdag.files.paths import read_text

        try:  # a regular file, under the size limit (not a FIFO, not /dev/zero)
            lines = read_text(self.path, "replay file").splitlines()
        except OsdagError as e:
            raise LLMError(f"cannot read the replay file: {e}") from None
        self.rows = []
        for n, line in enumerate(lines, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
                row["answer"]
            except (json.JSONDecodeError, KeyError, TypeError, ValueError, RecursionError):
                raise LLMError(f"{self.path}:{n}: not a recorded answer (a JSON object with \"answer\")") from None
            self.rows.append(row)
        self.used: set[int] = set()
        if self.rows and self.model == "replay":
            self.model = self.rows[0].get("model") or "replay"

    def _score(self, messages, prefix, options) -> list[float]:
        key = score_key(messages, prefix, options)
        for i, row in enumerate(self.rows):
            if row.get("key") == key and "scores" in row:
                return [float(x) for x in row["scores"]]
        raise LLMError(f"the replay file {self.path} has no recorded scores for this question "
                       f"({prefix[-60:]!r})")

    def complete(self, messages, schema=None, grammar=None, *, key=None) -> Reply:
        pick = None
        rows = [(i, r) for i, r in enumerate(self.rows) if "scores" not in r]
        for i, row in rows:
            if i not in self.used and row.get("key") == key:
                pick = i
                break
        if pick is None:
            for i, row in rows:
                if i not in self.used and not any(r.get("key") == key for _, r in rows):
                    pick = i
                    break
        if pick is None:
            raise LLMError(f"the replay file {self.path} has no more recorded answers for this prompt")
        self.used.add(pick)
        row = self.rows[pick]
        return Reply(str(row["answer"]), float(row.get("seconds") or 0.0))
