"""The read method: the reader settles what the words say; the model answers what it can
(word knowledge, with "none of these" and a margin), the user the rest.

A question nobody here can answer is raised as `osdag.errors.NeedsAnswer`, and nothing
is planned: never a guess, never an empty plan.
"""

from __future__ import annotations

import json

from osdag.model import Plan, Scene
from osdag.llm.reading import Reading


def _user_answer(answers: dict, q) -> tuple[str, ...] | None:
    """The user's answer to the reader's question `q` (by its text, its key or its phrase)."""
    if not answers:
        return None
    text = q.for_user().text
    for k in (text, q.key, q.phrase):
        for key, v in answers.items():
            if key == k or key.strip().lower() == k.strip().lower():
                return tuple(v) if not isinstance(v, str) else (v,)
    return None


def _not_a_choice(q, outside):
    """`q` again, saying why the answer given could not be used."""
    from osdag.llm.questions import Question as UserQuestion

    asked = q.for_user()
    said = ", ".join(outside)
    why = (f"'{said}' is not one of the choices ({', '.join(asked.candidates)}, or none)" if asked.candidates
           else f"'{said}' cannot be used here (only 'none', to plan without it)")
    return UserQuestion(asked.phrase, asked.kind, asked.candidates, f"{why}: {asked.text}")


def _nothing_to_do(instruction: str, scene: Scene):
    from osdag.llm.ground import Grounding
    from osdag.llm.questions import Question as UserQuestion, either

    g = Grounding(scene)
    movable = [o for o in scene.object_ids if o in g.movables]
    return UserQuestion(instruction, "unknown", movable,
                        f"I cannot tell what should move or change in '{instruction}': which of "
                        f"{either(movable)} go where?")


def _read_plan(instruction, scene, backend, reading: Reading, chooser, attempts, checks, name, on_attempt,
               answers=None):
    """The reader settles what the words say; the model answers the open questions it
    can (word knowledge, with "none of these" and a margin); the user answers the rest
    (`answers`, else `NeedsAnswer`)."""
    from osdag.errors import NeedsAnswer
    from osdag.llm.ask import ModelChooser
    from osdag.llm.planner import PlanResult, _finish, _provenance

    res = PlanResult(None, method="read")
    ask = None
    model_may = any(q.user is None for q in reading.questions) or any(q.kind == "place" for q in reading.questions)
    if chooser != "none" and (chooser is not None or backend is not None):
        ask = chooser if chooser is not None else ModelChooser(backend)
    dropped: dict[str, set[str]] = {}
    given: list[dict] = []
    for n in range(1, attempts + 1):
        got: dict[str, tuple[str, ...]] = {}
        seconds0 = ask.seconds if ask is not None else 0.0
        pending = list(reading.questions)
        resolved = reading
        for _round in range(4):  # an answer can open a question (where the fruit goes)
            open_qs = []
            for q in pending:
                if q.key in got:
                    continue
                mine = _user_answer(answers, q)
                if mine is not None:
                    outside = [o for o in mine if o not in q.options]
                    if outside:  # never read as "none": asked again, with the reason and the choices
                        raise NeedsAnswer([_not_a_choice(q, outside)])
                    got[q.key] = tuple(mine)
                    if n == 1:
                        given.append({"question": q.for_user().text, "answer": list(got[q.key])})
                    continue
                opts = [o for o in q.options if o not in dropped.get(q.key, set())]
                ans = None
                # the model answers word knowledge only (which objects are 'the fruit');
                # where a thing goes when no place is named is the user's to say (the
                # 270M model's place answers were wrong where it was tried: para-t4)
                if ask is not None and q.user is None and opts and q.kind == "members":
                    ans = ask.members(scene, q.phrase, opts, q.many)
                    if ans and len(opts) > 2 and 2 * len(ans) >= len(opts):
                        # half the scene's things or more: no category the 270M model is to be
                        # trusted on ("the food" was apple, banana, cup, spoon and both bowls) —
                        # the user says which
                        ans = None
                if ans:  # None: unsure (below the margin); (): none of these
                    got[q.key] = tuple(ans)
                else:
                    open_qs.append(q.for_user("missing" if ans == () else None))
            if open_qs:
                raise NeedsAnswer(open_qs)
            resolved = reading.resolve(got)
            pending = [q for q in resolved.questions if q.key not in got]
            if not pending:
                break
        secs = (ask.seconds - seconds0) if ask is not None else 0.0
        res.reasoning_seconds += secs
        mr = resolved.meaning()
        res.meaning = mr
        res.reading = resolved
        if mr.is_empty and not mr.states:  # an empty plan is never written
            raise NeedsAnswer([_nothing_to_do(instruction, scene)])
        from osdag.llm.crew import stuck, without

        # the robots the words leave out get no task: planned on the scene without them
        gone = resolved.excluded
        both = sorted({r for m in mr.moves for r in (m.via or ()) if r in gone})
        if both:  # "arm_b is broken … arm_b puts the cup": which?
            from osdag.llm.questions import Question as UserQuestion

            raise NeedsAnswer([UserQuestion(" and ".join(both), "ambiguous", both,
                                            f"{' and '.join(both)} is left out and also named to do the work: which?")])
        from osdag.llm.skipped import _verbatim

        q = stuck(scene, gone, [m.object for m in mr.moves], _verbatim(instruction, resolved.excluded_words)) \
            if gone else None
        if q is not None:
            said = next((v for k, v in (answers or {}).items() if k in (q.text, q.phrase)), None)
            if said is None:
                raise NeedsAnswer([q])
            gone = tuple(r for r in gone if r not in (said if not isinstance(said, str) else (said,)))
        plan, sched = _finish(res, mr, without(scene, gone), resolved, checks, name,
                              json.dumps(mr.to_data()), secs, n, on_attempt)
        if plan is not None:
            res.makespan = sched.makespan
            res.asked = list(ask.log) if ask is not None else []
            extra = {"questions": [{"ask": a.question, "answer": a.answer} for a in res.asked]}
            if given:
                extra["answers"] = given
            if reading.matched:
                extra["matched"] = [{"word": w, "as": m} for w, m in reading.matched]
            if gone:  # the robots the words left out (`osdag.llm.crew`)
                extra["left_out"] = list(gone)
            prov = _provenance(backend if res.asked else None, "goals", "read", n,
                               res.reasoning_seconds, res.repairs, **extra)
            res.plan = Plan(name, scene, plan.tasks, provenance=prov)
            return res
        if ask is None or not model_may:
            break
        # ask again without the objects the findings name (typed: never the sentences)
        named = {x for f in res.attempts[-1].findings for x in (f.object, f.got) if isinstance(x, str)}
        for k, v in got.items():
            dropped.setdefault(k, set()).update(o for o in v if o in named)
    res.asked = list(ask.log) if ask is not None else []
    return res


def _ask_user_first(reading: Reading, answers, backend=None, scene: Scene | None = None,
                    ask_model: bool = False) -> Reading:
    """json / tasks: a phrase only the user can settle (ambiguous, missing, a count) is
    asked before any model writes an answer; with `ask_model` (tasks mode, a backend
    that scores) the word-knowledge questions ("the fruit") are put to the model first,
    as in the read method, so that the task list is checked against them. The reading
    with the answers (unchanged when some stay open)."""
    from osdag.errors import NeedsAnswer
    from osdag.llm.ask import ModelChooser
    from osdag.llm.backends import LLMError

    # words only the reader could not read (`osdag.llm.residue`) are the model's to read here
    asks = [q for q in reading.questions if not q.key.startswith("if:res")]
    open_qs = [q.for_user() for q in asks if q.user is not None and _user_answer(answers, q) is None]
    if open_qs:
        raise NeedsAnswer(open_qs)
    got = {q.key: _user_answer(answers, q) for q in asks}
    if ask_model and backend is not None and any(v is None for v in got.values()):
        ask = ModelChooser(backend)
        for q in asks:
            if got[q.key] is not None or q.user is not None or q.kind != "members":
                continue
            try:
                ans = ask.members(scene, q.phrase, list(q.options), q.many)
            except LLMError:  # a backend that cannot score: the model writes it all
                break
            if not ans:
                raise NeedsAnswer([q.for_user("missing" if ans == () else None)])
            got[q.key] = ans
    if asks and all(v is not None for v in got.values()):  # every one answered: settled
        return reading.resolve({k: tuple(o for o in v) for k, v in got.items()})
    return reading
