// The run page: the DAG with each task's state, the Gantt growing lane by lane, the
// blocked list, the figures, the result, the latest physics frame.
"use strict";
(() => {
  const $ = (id) => document.getElementById(id);
  let state = null;

  function badge(s) {
    const b = $("status");
    const ok = s.result && (s.result.success ?? s.result.complete);
    b.textContent = s.status === "finished" ? (ok ? "finished: success" : "finished: incomplete") : s.status;
    b.className = "badge " + (s.status.startsWith("waiting") ? "waiting" : s.status) +
      (s.status === "finished" ? (ok ? " ok" : " bad") : "");
  }

  // Columns by dependency depth; within a column, tasks near the rows of their dependencies.
  function drawDag(s) {
    const W = 215, H = 46, GX = 50, GY = 14, PAD = 12;
    const g = $("dag");
    g.replaceChildren();
    const cols = [];
    for (const t of s.tasks) (cols[t.layer] ||= []).push(t);
    const row = {};
    cols.forEach((col, c) => {
      if (c > 0) {
        const key = (t) => (t.deps.length ? t.deps.reduce((a, d) => a + (row[d] ?? 0), 0) / t.deps.length : 0);
        col.sort((a, b) => key(a) - key(b) || a.id - b.id);
      }
      col.forEach((t, i) => { row[t.id] = i; });
    });
    const rows = Math.max(1, ...cols.map((c) => c.length));
    const width = PAD * 2 + cols.length * W + (cols.length - 1) * GX;
    const height = PAD * 2 + rows * H + (rows - 1) * GY;
    g.setAttribute("viewBox", `0 0 ${width} ${height}`);
    g.style.maxWidth = `${width * 1.3}px`;
    const pos = (t) => [PAD + t.layer * (W + GX), PAD + row[t.id] * (H + GY)];
    const byId = Object.fromEntries(s.tasks.map((t) => [t.id, t]));
    const defs = osdag.svg("defs");
    const m = osdag.svg("marker", { id: "arrow", viewBox: "0 0 8 8", refX: 8, refY: 4, markerWidth: 7, markerHeight: 7, orient: "auto" });
    m.append(osdag.svg("path", { d: "M0,0 L8,4 L0,8 z", fill: "#9aa3ad" }));
    defs.append(m);
    g.append(defs);
    for (const t of s.tasks) {
      for (const d of t.deps) {
        const [x1, y1] = pos(byId[d]), [x2, y2] = pos(t);
        const a = [x1 + W, y1 + H / 2], b = [x2, y2 + H / 2], mx = (a[0] + b[0]) / 2;
        g.append(osdag.svg("path", { class: "edge", "marker-end": "url(#arrow)",
          d: `M${a[0]},${a[1]} C${mx},${a[1]} ${mx},${b[1]} ${b[0]},${b[1]}` }));
      }
    }
    for (const t of s.tasks) {
      const [x, y] = pos(t);
      const n = osdag.svg("g", { class: `node ${t.state}`, "data-task": t.id, "data-state": t.state,
        transform: `translate(${x},${y})` });
      n.append(osdag.svg("rect", { width: W, height: H, rx: 6 }));
      const who = t.by && t.by !== t.robot ? `${t.robot} → ${t.by}` : t.robot;
      n.append(osdag.svg("text", { x: 8, y: 17, class: "id" }, `${t.id} · ${who}`));
      const label = t.label.length > 33 ? t.label.slice(0, 32) + "…" : t.label;
      n.append(osdag.svg("text", { x: 8, y: 35 }, label));
      n.append(osdag.svg("title", {}, `task ${t.id}: ${t.label} — ${t.state}` + (t.attempt > 1 ? ` (attempt ${t.attempt})` : "")));
      g.append(n);
    }
  }

  function drawGantt(s) {
    const g = $("gantt");
    g.replaceChildren();
    const lanes = s.robots.map((r) => r.id);
    const L = 90, R = 20, T = 10, LANE = 34, AX = 24, width = 1000;
    const now = osdag.clock(s);
    const ends = s.bars.map((b) => Math.max(b.end ?? now, b.expected_end));
    const span = Math.max(1, now, s.lower_bound || 0, ...ends) * 1.04;
    const x = (t) => L + (t / span) * (width - L - R);
    const height = T + lanes.length * LANE + AX;
    g.setAttribute("viewBox", `0 0 ${width} ${height}`);
    lanes.forEach((r, i) => {
      const y = T + i * LANE;
      g.append(osdag.svg("line", { x1: L, x2: width - R, y1: y + LANE, y2: y + LANE, stroke: "#eef0f2" }));
      g.append(osdag.svg("text", { x: 6, y: y + LANE / 2 + 4 }, r));
    });
    const axis = osdag.svg("g", { class: "axis" });
    const step = [0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000].find((v) => span / v <= 12) || 2000;
    for (let t = 0; t <= span; t += step) {
      const y = T + lanes.length * LANE;
      axis.append(osdag.svg("line", { x1: x(t), x2: x(t), y1: T, y2: y + 4 }));
      axis.append(osdag.svg("text", { x: x(t) - 6, y: y + 17 }, `${+t.toFixed(1)}`));
    }
    g.append(axis);
    for (const b of s.bars) {
      const i = lanes.indexOf(b.robot), y = T + i * LANE + 5, h = LANE - 10;
      const end = b.end ?? Math.max(b.start, now);
      if (b.end === null) {
        g.append(osdag.svg("rect", { class: "bar-expected", x: x(b.start), y, width: Math.max(1, x(b.expected_end) - x(b.start)), height: h, rx: 3 }));
      }
      const bar = osdag.svg("rect", { class: b.status, x: x(b.start), y, width: Math.max(1, x(end) - x(b.start)),
        height: h, rx: 3, stroke: "#7b8490", "data-task": b.id, "data-status": b.status });
      bar.append(osdag.svg("title", {}, `task ${b.id} (attempt ${b.attempt}): ${b.status}, ${b.start.toFixed(2)} → ${b.end === null ? "…" : b.end.toFixed(2)} s` + (b.note ? ` — ${b.note}` : "")));
      g.append(bar);
      g.append(osdag.svg("text", { x: x(b.start) + 4, y: y + h / 2 + 4 }, `${b.id}`));
    }
    const bottom = T + lanes.length * LANE;
    if (s.lower_bound) {
      g.append(osdag.svg("line", { class: "lb", x1: x(s.lower_bound), x2: x(s.lower_bound), y1: T, y2: bottom }));
      g.append(osdag.svg("text", { class: "lb-label", x: x(s.lower_bound) - 3, y: T + 9, "text-anchor": "end" }, "lower bound"));
    }
    if (s.status !== "finished") g.append(osdag.svg("line", { class: "clock", x1: x(now), x2: x(now), y1: T, y2: bottom }));
  }

  function drawFigures(s) {
    $("clock").textContent = osdag.fmt(osdag.clock(s));
    $("sofar").textContent = osdag.fmt(s.makespan_so_far);
    $("lb").textContent = osdag.fmt(s.lower_bound);
    const done = s.tasks.filter((t) => t.state === "done").length;
    $("count").textContent = `${done} / ${s.tasks.length}`;
  }

  function drawBlocked(s) {
    const ul = $("blocked");
    ul.replaceChildren();
    for (const b of s.blocked) {
      const t = s.tasks.find((x) => x.id === b.id);
      ul.append(osdag.el("li", { "data-task": b.id }, osdag.el("b", { text: `task ${b.id}` }),
        ` ${t ? t.label : ""} — ${b.reason}`));
    }
    if (!s.blocked.length) ul.append(osdag.el("li", { class: "muted", text: "nothing is blocked" }));
  }

  function drawResult(s) {
    const box = $("result-box");
    if (!s.result) { box.classList.add("hidden"); return; }
    box.classList.remove("hidden");
    const r = s.result;
    const rows = [["makespan", osdag.fmt(r.makespan)], ["complete", r.complete ? "yes" : "no"]];
    if ("success" in r) rows.push(["success", r.success ? "yes" : "no"]);
    if ("lower_bound" in r) rows.push(["lower bound", osdag.fmt(r.lower_bound)]);
    if ("gap" in r) rows.push(["gap to the bound", `${(100 * r.gap).toFixed(1)} %`]);
    rows.push(["policy", r.policy]);
    const t = osdag.el("table", { id: "figures" });
    for (const [k, v] of rows) t.append(osdag.el("tr", { "data-key": k }, osdag.el("th", { text: k }), osdag.el("td", { text: v })));
    const tasks = osdag.el("table", { id: "result-tasks" },
      osdag.el("tr", {}, ...["task", "robot", "start", "end", "status"].map((h) => osdag.el("th", { text: h }))));
    for (const x of r.tasks) {
      tasks.append(osdag.el("tr", {}, osdag.el("td", { text: x.id }), osdag.el("td", { text: x.robot }),
        osdag.el("td", { class: "n", text: x.start.toFixed(2) }), osdag.el("td", { class: "n", text: x.end.toFixed(2) }),
        osdag.el("td", { text: x.status || "done" })));
    }
    $("result").replaceChildren(t, osdag.el("br"), tasks);
    for (const b of r.blocked || []) $("result").append(osdag.el("p", { text: `task ${b.id}: blocked: ${b.reason}` }));
    $("json").textContent = JSON.stringify(r, null, 1);
  }

  function drawFrame(s) {
    if (s.frame === null) return;
    $("frame-box").classList.remove("hidden");
    const img = $("frame");
    if (img.dataset.n !== String(s.frame)) { img.dataset.n = s.frame; img.src = `/api/frame.png?n=${s.frame}`; }
  }

  function drawPeople(s) {
    if (!s.humans.length) return;
    $("people").classList.remove("hidden");
    const ul = $("workers");
    ul.replaceChildren();
    for (const h of s.humans) {
      const p = s.prompts[h];
      const what = p ? `task ${p.task} — ${p.label}` + (p.due_now && !p.answer ? " (due: the run waits for the answer)" : "")
        + (p.answer && p.answer.pending ? ` (pending early answer: ${p.answer.verdict} — withdraw it on the worker page)` : "") : "nothing to do now";
      ul.append(osdag.el("li", {}, osdag.el("a", { href: `/worker/${encodeURIComponent(h)}`, text: h }), `: ${what}`));
    }
  }

  function draw() {
    const s = state;
    $("plan").textContent = s.plan;
    $("about").textContent = `${s.mode} · policy ${s.policy}` + (s.speed ? ` · ${s.speed}× real time` : "");
    document.title = `OSDAG — ${s.plan}`;
    badge(s); drawFigures(s); drawDag(s); drawGantt(s); drawBlocked(s); drawResult(s); drawFrame(s); drawPeople(s);
  }

  osdag.connect((s) => { state = s; draw(); }, (c) => { $("conn").textContent = c; });
  // between reports the clock moves on: redraw what depends on it
  setInterval(() => { if (state && state.status === "running" && state.speed) { drawFigures(state); drawGantt(state); } }, 100);
})();
