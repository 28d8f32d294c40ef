// The worker page: the person's current task in large type, Done / Failed, what comes next.
"use strict";
(() => {
  const $ = (id) => document.getElementById(id);
  const robot = decodeURIComponent(location.pathname.split("/worker/")[1] || "");
  let state = null;
  let sent = null; // "task:attempt" of the answer this page has just sent

  function current(s) { return s.prompts[robot] || null; }

  function draw() {
    const s = state, p = current(s);
    $("who").textContent = robot;
    $("about").textContent = `${s.plan} · ${s.mode}`;
    document.title = `OSDAG — ${robot}`;
    const b = $("status");
    b.textContent = s.status; b.className = "badge " + (s.status.startsWith("waiting") ? "waiting" : s.status);
    const key = p ? `${p.task}:${p.attempt}` : null;
    const box = $("current-box");
    box.dataset.task = p ? p.task : "";
    box.dataset.attempt = p ? p.attempt : "";
    if (p) {
      $("current").textContent = `Task ${p.task} — ${p.label}`;
      $("meta").textContent = `attempt ${p.attempt} · started at t = ${p.since.toFixed(1)} s · expected done at t = ${p.due.toFixed(1)} s`;
      $("due").textContent = p.due_now && !p.answer ? "Due now — the run waits for your answer." : "";
      $("note").textContent = p.answer ? `Pending early answer: ${p.answer.verdict}${p.answer.reason ? ` (${p.answer.reason})` : ""}. The run books it when the task is due (t = ${p.due.toFixed(1)} s); until then you can withdraw it.` : "";
    } else {
      $("current").textContent = s.status === "finished" ? "The run is over." : "Nothing to do right now.";
      $("meta").textContent = s.status === "finished" && s.result ? `makespan ${osdag.fmt(s.result.makespan)} · ${(s.result.success ?? s.result.complete) ? "every task done" : "not every task was done"}` : "";
      $("due").textContent = ""; $("note").textContent = "";
    }
    $("pending-box").classList.toggle("hidden", !(p && p.answer && p.answer.pending));
    const open = p && !p.answer && sent !== key;
    $("done").disabled = !open;
    $("failed").disabled = !open;
    if (!open) $("failform").classList.add("hidden");
    if (sent !== null && sent !== key) sent = null;

    const next = $("next");
    next.replaceChildren();
    const mine = s.tasks.filter((t) => (t.robot === robot || t.robot.split("|").includes(robot))
      && ["waiting", "ready"].includes(t.state) && (!p || t.id !== p.task));
    for (const t of mine) {
      const why = s.blocked.find((x) => x.id === t.id);
      next.append(osdag.el("li", { "data-task": t.id }, osdag.taskName(t) + " ",
        osdag.el("span", { class: "muted", text: why ? `(${why.reason})` : `(${t.state})` })));
    }
    if (!mine.length) next.append(osdag.el("li", { class: "muted", text: "nothing more for you in this plan" }));

    const ans = $("answered");
    ans.replaceChildren();
    for (const a of s.answers.filter((a) => a.robot === robot)) {
      const t = s.tasks.find((x) => x.id === a.task);
      ans.append(osdag.el("li", { "data-task": a.task }, `Task ${a.task} — ${t ? t.label : ""}: ${a.verdict}` +
        (a.attempt > 1 ? ` (attempt ${a.attempt})` : "") + (a.reason ? ` — ${a.reason}` : "")));
    }
    if (!ans.children.length) ans.append(osdag.el("li", { class: "muted", text: "none yet" }));
  }

  async function send(verdict, reason) {
    const p = current(state);
    if (!p) return;
    sent = `${p.task}:${p.attempt}`;
    $("error").textContent = "";
    draw();
    try {
      const r = await fetch("/api/answer", { method: "POST", headers: { "Content-Type": "application/json" },
        body: JSON.stringify({ robot, task: p.task, attempt: p.attempt, verdict, reason }) });
      const body = await r.json().catch(() => ({}));
      if (!r.ok) { sent = null; $("error").textContent = body.error || `the server answered ${r.status}`; draw(); }
    } catch (e) {
      sent = null; $("error").textContent = "could not reach the run: try again"; draw();
    }
  }

  async function withdraw() {
    const p = current(state);
    if (!p || !p.answer) return;
    $("error").textContent = "";
    try {
      const r = await fetch("/api/withdraw", { method: "POST", headers: { "Content-Type": "application/json" },
        body: JSON.stringify({ robot, task: p.task, attempt: p.attempt }) });
      const body = await r.json().catch(() => ({}));
      if (!r.ok) $("error").textContent = body.error || `the server answered ${r.status}`;
      else { sent = null; draw(); } // the page's own Done is open again (the feed may have told us first)
    } catch (e) {
      $("error").textContent = "could not reach the run: try again";
    }
  }

  $("withdraw").addEventListener("click", withdraw);
  $("done").addEventListener("click", () => send("done"));
  $("failed").addEventListener("click", () => { $("failform").classList.remove("hidden"); $("reason").focus(); });
  $("cancel-failed").addEventListener("click", () => $("failform").classList.add("hidden"));
  $("send-failed").addEventListener("click", () => {
    const reason = $("reason").value.trim();
    if (!reason) { $("error").textContent = "please say what went wrong"; return; }
    $("reason").value = "";
    send("failed", reason);
  });

  osdag.connect((s) => { state = s; draw(); }, (c) => { $("conn").textContent = c; });
})();
