"""LLM planning: from an instruction and a scene to a plan file.

The paper's first half, with the scene's `goal` out of the loop: the planner reads the
instruction and the scene only (the goal is the judge's key: `osdag eval`, the dry
run's goal check, `osdag plan --from-goal`).

    instruction ──read──▶ what the words settle ──(model: what they leave open)──▶ MR
        ──compile──▶ tasks ──validate, dry run, instruction checks──▶ plan (or ask again)

Modules:

* `instruction` — the instruction reader and its checks (named, negated, place, order,
  state, extra), from the words and the scene alone;
* `ask` — small questions for a model (which objects "the fruit" means; where a thing
  goes) answered by log-likelihood, and the choosers (model, random, first, overlap);
* `meaning` — the meaning representation: moves with order, untouched objects,
  final states, handoffs;
* `compile` — the deterministic MR → tasks compiler;
* `prompt`   — the grounded prompt Φ(I, {S(N_i)}, {A(N_i)}, σ) and its token count;
* `schema` / `decode` — answer schemas made from the scene (feasibility-constrained
  decoding), their GBNF form, and the choice decoder for the embedded model;
* `backends` — the settings and llama.cpp (embedded); `ollama_backend`,
  `openai_backend`, `replay_backend` the others;
* `answerer` — who answers what the words leave open (reader, model, a chooser, the
  model's JSON or task list): the one object `make_plan` is given;
* `hands`    — the tasks decoder's view of a list as it is written, on core's world;
* `planner`  — the read / ask / check / ask-again loop and the plan's provenance;
* `bench`    — the instruction benchmark's cases and its strict judge (SR, SSE);
* `evaluate` — planners, ablations and controls over the benchmark; the paper's tables;
* `cli`      — `osdag plan` and `osdag eval` (`register(app)`).

Where things are, what each hand holds and what is open are core's world
(`osdag.core.world.World`, `osdag.core.rollforward`): llm/ keeps no copy of it
(tests/test_llm_world.py). Heavy clients (ollama, openai, llama_cpp) are imported only
when a backend is built.
"""
