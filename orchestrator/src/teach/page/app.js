"use strict";
// The teach page: polls the pending comparison, replays both
// demonstrations in motion, posts the answer. It never decides anything.
const token = new URLSearchParams(location.search).get("token") || "";
const auth = { "x-teach-token": token };
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2", "#bcbd22", "#7f7f7f"];
const $ = (id) => document.getElementById(id);
const SVGNS = "http://www.w3.org/2000/svg";
let mode = "teach", reviewIndex = 0, reviewCount = 0;
let current = null, arena = null, settings = null, busy = false;
// The last status the server gave: once the run is over, a server that is
// gone is expected, not a disconnection.
let lastStatus = "connecting";
let step = 0, playing = true, horizon = 1;
// Answers this page saw acknowledged (never reset: a reader that polls
// slower than the next comparison arrives still sees every one).
let acks = 0;

function el(name, attrs, parent) {
  const e = document.createElementNS(SVGNS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function setStatus(s, text) {
  const st = $("status");
  st.dataset.status = s;
  st.textContent = text || s;
}

function message(text) { $("message").textContent = text || ""; }
// A refusal (409, 422, …) stays until this page's next answer is taken.
function notice(text) { $("notice").textContent = text || ""; }

async function poll() {
  try {
    const url = mode === "review" ? `api/state?item=${reviewIndex}` : "api/state";
    const r = await fetch(url, { headers: auth, cache: "no-store" });
    const s = await r.json();
    if (!r.ok) { notice(s.error || r.statusText); setStatus("refused", "refused"); return; }
    render(s);
  } catch (e) {
    if (lastStatus === "finished" || lastStatus === "stopped") return;
    setStatus("disconnected", "disconnected: teach has ended or is restarting");
  }
}

// The run's settings, shown in one place (#settings): one row per entry.
const SETTINGS = [["scenario", "scenario"], ["task", "task"], ["robots", "robots"], ["protocol", "protocol"], ["selection", "selection"], ["results in", "results"]];

function showSettings(st) {
  if (settings && JSON.stringify(settings) === JSON.stringify(st)) return;
  settings = st;
  const dl = $("settings-list");
  dl.replaceChildren();
  for (const [label, key] of SETTINGS) {
    if (st[key] == null) continue;
    const dt = document.createElement("dt"); dt.textContent = label; dl.appendChild(dt);
    const dd = document.createElement("dd"); dd.textContent = st[key]; dd.id = `setting-${key}`; dl.appendChild(dd);
  }
  $("better").textContent = st.better;
}

function render(s) {
  mode = s.mode;
  arena = s.arena;
  showSettings(s.settings);
  if (mode === "review") {
    $("title").textContent = "Review of a finished run: what the expert answered";
    document.title = "swarm-ppl · review";
  }
  const statusText = { computing: "the robot is learning…", waiting: "your answer, please", finished: mode === "review" ? `review of a finished run (${s.settings.results})` : `finished: thank you — the results are in ${s.settings.results}`, stopped: "stopped: run the same command again to resume" };
  lastStatus = s.status;
  setStatus(s.status, statusText[s.status] || s.status);
  if (mode === "teach" && (s.status === "finished" || s.status === "stopped")) {
    $("question").dataset.id = "";
    current = null;
    enableAnswers(false);
  }
  if (mode === "review") {
    reviewCount = s.review.count;
    $("review-nav").hidden = false;
    $("review-pos").textContent = reviewCount ? `comparison ${reviewIndex + 1} of ${reviewCount}` : "no comparisons";
  }
  const p = s.pending;
  if (p && (!current || current.id !== p.id || current.call !== p.call)) show(p);
  if (!p && current && mode === "teach") {
    $("question").dataset.id = "";
    current = null;
    enableAnswers(false);
  }
  plot(s.given || []);
}

function show(p) {
  current = p;
  const q = $("question");
  q.dataset.id = p.id;
  q.dataset.call = p.call;
  q.dataset.question = p.question;
  q.dataset.alpha = p.alpha == null ? "" : String(p.alpha);
  q.dataset.newOutcome = JSON.stringify(p.new.outcome);
  q.dataset.otherOutcome = JSON.stringify(p.other.outcome);
  q.dataset.replayMatches = String(p.new.replay_matches && p.other.replay_matches);
  q.dataset.answered = "";
  $("call").textContent = p.call;
  $("qnum").textContent = p.question + 1;
  $("alpha").textContent = p.alpha == null ? "–" : Number(p.alpha).toPrecision(4);
  $("new-call").textContent = p.new.call;
  $("other-call").textContent = p.other.call;
  $("new-desc").textContent = p.new.describe + (p.new.replay_matches ? "" : " (replay differs!)");
  $("other-desc").textContent = p.other.describe + (p.other.replay_matches ? "" : " (replay differs!)");
  horizon = Math.max(1, p.new.paths[0].length - 1, p.other.paths[0].length - 1);
  $("scrub").max = horizon;
  step = 0;
  draw($("new-svg"), p.new);
  draw($("other-svg"), p.other);
  for (const b of document.querySelectorAll("#answer-buttons button")) {
    b.classList.toggle("given", mode === "review" && b.dataset.answer === p.answer);
  }
  enableAnswers(mode === "teach");
  if (mode === "review") message(`answer given: ${p.answer}`);
}

function enableAnswers(on) {
  for (const b of document.querySelectorAll("#answer-buttons button")) b.disabled = !on;
}

function draw(svg, demo) {
  // A number is a square's side, a pair [width, height] a rectangle.
  const [aw, ah] = Array.isArray(arena.size) ? arena.size : [arena.size, arena.size];
  svg.replaceChildren();
  svg.setAttribute("viewBox", `0 0 ${aw} ${ah}`);
  const g = el("g", { transform: `translate(0 ${ah}) scale(1 -1)` }, svg);
  const tile = arena.tile_size;
  // Tiles are numbered row by row (row · cols + col), as the world counts them.
  const cols = Math.max(1, Math.ceil(aw / tile)), rows = Math.max(1, Math.ceil(ah / tile));
  for (const i of demo.counted_tiles) {
    const row = Math.floor(i / cols), col = i % cols;
    el("rect", { x: col * tile, y: row * tile, width: Math.min(tile, aw - col * tile), height: Math.min(tile, ah - row * tile), fill: "#ffe9a8", class: "counted" }, g);
  }
  for (let k = 1; k < cols; k++) {
    el("line", { x1: k * tile, y1: 0, x2: k * tile, y2: ah, stroke: "#eee", "stroke-width": 0.5 }, g);
  }
  for (let k = 1; k < rows; k++) {
    el("line", { x1: 0, y1: k * tile, x2: aw, y2: k * tile, stroke: "#eee", "stroke-width": 0.5 }, g);
  }
  el("rect", { x: 0, y: 0, width: aw, height: ah, fill: "none", stroke: "#333", "stroke-width": 2 }, g);
  for (const w of arena.walls) {
    el("line", { x1: w.from[0], y1: w.from[1], x2: w.to[0], y2: w.to[1], stroke: "#333", "stroke-width": w.thickness || arena.wall_thickness, "stroke-linecap": "square" }, g);
  }
  for (const b of arena.boxes) {
    el("rect", { x: b.min[0], y: b.min[1], width: b.max[0] - b.min[0], height: b.max[1] - b.min[1], fill: "#555" }, g);
  }
  if (arena.goal) {
    el("circle", { cx: arena.goal.center[0], cy: arena.goal.center[1], r: arena.goal.radius, fill: "#9be39b", stroke: "#2a7" }, g);
  }
  // The whole path faintly from the start (a robot that turns on the spot
  // still shows where it goes), the start marked, then the trail so far and
  // the robot on top.
  const colour = (r) => COLORS[r % COLORS.length];
  demo.paths.forEach((path, r) => {
    el("polyline", { class: "path-full", fill: "none", stroke: colour(r), "stroke-width": 1, "stroke-opacity": 0.22, points: path.map((p) => p.join(",")).join(" ") }, g);
    const side = arena.robot_radius * 1.6, [sx, sy] = path[0];
    el("rect", { class: "start", x: sx - side / 2, y: sy - side / 2, width: side, height: side, fill: "none", stroke: colour(r), "stroke-width": 1.2 }, g);
  });
  demo.trails = demo.paths.map((path, r) => el("polyline", { class: "trail", fill: "none", stroke: colour(r), "stroke-width": 1.4, "stroke-opacity": 0.75, points: "" }, g));
  demo.bodies = demo.paths.map((path, r) => el("circle", { class: "robot", r: arena.robot_radius, fill: colour(r), stroke: "#000", "stroke-width": 0.5 }, g));
  demo.drawnTo = -1;
  pose(demo, 0);
}

function pose(demo, h) {
  demo.paths.forEach((path, r) => {
    const k = Math.min(h, path.length - 1);
    const [x, y] = path[k];
    demo.bodies[r].setAttribute("cx", x);
    demo.bodies[r].setAttribute("cy", y);
    demo.trails[r].setAttribute("points", path.slice(0, k + 1).map((p) => p.join(",")).join(" "));
  });
}

function frame() {
  if (current && playing) {
    step += Number($("speed").value);
    if (step > horizon) step = 0;
  }
  if (current) {
    pose(current.new, step);
    pose(current.other, step);
    $("scrub").value = step;
    $("step").textContent = step;
  }
  requestAnimationFrame(frame);
}

async function answer(a) {
  if (mode !== "teach" || !current || busy) return;
  busy = true;
  enableAnswers(false);
  const id = current.id;
  try {
    const r = await fetch("api/answer", { method: "POST", headers: { ...auth, "content-type": "application/json" }, body: JSON.stringify({ id, answer: a }) });
    const j = await r.json();
    if (r.ok) {
      $("question").dataset.answered = String(id);
      acks += 1;
      document.body.dataset.acks = String(acks);
      message(`saved: ${a}`);
      notice("");
    } else {
      notice(j.error || r.statusText);
      // The refused comparison is no longer this page's to answer: the
      // next poll shows what is pending now.
      current = null;
      $("question").dataset.id = "";
    }
  } catch (e) {
    message("could not reach teach: the answer was not saved");
    enableAnswers(true);
  }
  busy = false;
  poll();
}

function plot(given) {
  const svg = $("plot");
  svg.replaceChildren();
  const W = 1000, Hh = 130;
  svg.setAttribute("viewBox", `0 0 ${W} ${Hh}`);
  if (!given.length) return;
  const maxCall = Math.max(...given.map((g) => g.call), 2);
  const maxQ = Math.max(...given.map((g) => g.question), 3) + 1;
  const x = (c) => 30 + (c - 1) * (W - 50) / Math.max(1, maxCall - 1);
  const y = (q) => Hh - 18 - q * (Hh - 30) / maxQ;
  el("line", { x1: 30, y1: Hh - 12, x2: W - 10, y2: Hh - 12, stroke: "#999" }, svg);
  const label = el("text", { x: 30, y: Hh - 1, "font-size": 10, fill: "#555" }, svg);
  label.textContent = `call → (1 … ${maxCall}); up: question within the call`;
  const fill = { better: "#2a7", worse: "#c33", same: "#888", skip: "none" };
  for (const g of given) {
    const c = el("circle", { cx: x(g.call), cy: y(g.question), r: 4, fill: fill[g.answer], stroke: g.answer === "skip" ? "#555" : "none" }, svg);
    const t = el("title", {}, c);
    t.textContent = `call ${g.call}, question ${g.question + 1}: ${g.answer}` + (g.alpha == null ? "" : `, α that chose it = ${Number(g.alpha).toPrecision(4)}`);
  }
}

// The shortcuts belong to the page, whichever control was used last: the
// key is taken from the focused control (a select would change its value,
// a slider move, a button click) and the control let go of.
const ANSWER_KEYS = { ArrowLeft: "better", ArrowRight: "worse", " ": "same", s: "skip", S: "skip" };
const REVIEW_KEYS = { ArrowLeft: "prev", ArrowRight: "next" };
document.addEventListener("keydown", (e) => {
  if (e.ctrlKey || e.altKey || e.metaKey) return;
  const act = mode === "review" ? REVIEW_KEYS[e.key] : ANSWER_KEYS[e.key];
  if (!act) return;
  e.preventDefault();
  letGo();
  if (mode === "review") $(act).click(); else answer(act);
}, true);
function letGo() {
  const a = document.activeElement;
  if (a && a !== document.body && typeof a.blur === "function") a.blur();
}
for (const b of document.querySelectorAll("#answer-buttons button")) b.addEventListener("click", () => { b.blur(); answer(b.dataset.answer); });
$("play").addEventListener("click", () => { playing = !playing; $("play").textContent = playing ? "pause" : "play"; letGo(); });
$("speed").addEventListener("change", letGo);
$("scrub").addEventListener("input", () => { step = Number($("scrub").value); playing = false; $("play").textContent = "play"; });
$("scrub").addEventListener("change", letGo);
$("prev").addEventListener("click", () => { if (reviewIndex > 0) { reviewIndex--; current = null; poll(); } });
$("next").addEventListener("click", () => { if (reviewIndex + 1 < reviewCount) { reviewIndex++; current = null; poll(); } });
requestAnimationFrame(frame);
poll();
setInterval(() => { if (mode === "teach") poll(); }, 300);
