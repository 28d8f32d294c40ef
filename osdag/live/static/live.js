// OSDAG live view: what both pages share — the state stream, the clock, small DOM helpers.
"use strict";
const osdag = (() => {
  const SVG = "http://www.w3.org/2000/svg";

  // Follow the run: `onState(state)` gets every snapshot the server sends (and again on
  // every reconnect); `onConn(text)` hears of the connection ("live", "reconnecting…").
  function connect(onState, onConn) {
    const es = new EventSource("/api/events");
    es.addEventListener("state", (ev) => {
      const s = JSON.parse(ev.data);
      s.received = performance.now();
      onConn && onConn("live");
      onState(s);
    });
    es.onerror = () => onConn && onConn(es.readyState === EventSource.CLOSED ? "disconnected" : "reconnecting…");
    return es;
  }

  // The run's clock now: the last reported time, moved on at the run's pace while it runs
  // (a paced dry run), never past the next end the run expects (the server speaks then).
  function clock(s) {
    if (s.status !== "running" || !s.speed) return s.now;
    const open = s.bars.filter((b) => b.end === null).map((b) => b.expected_end);
    if (!open.length) return s.now;
    const t = s.now + ((performance.now() - s.received) / 1000) * s.speed;
    return Math.min(t, Math.min(...open));
  }

  function el(tag, attrs = {}, ...kids) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (k === "class") e.className = v; else if (k === "text") e.textContent = v; else e.setAttribute(k, v);
    }
    for (const k of kids) e.append(k);
    return e;
  }

  function svg(tag, attrs = {}, text) {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  }

  const fmt = (t) => (t === null || t === undefined ? "—" : `${Number(t).toFixed(1)} s`);
  const taskName = (t) => `Task ${t.id} — ${t.label}`;

  return { connect, clock, el, svg, fmt, taskName };
})();
