// froth view's page: a list of runs, a foam player over their snapshots, their timeseries
// as plots with a cursor tied to the player, the config and summary — or, live, the
// simulation's latest frame, its controls and its timeseries as it grows.

import { parseNpy } from "./npy.js";
import { drawFoam, foamStats, legend } from "./foam.js";
import { linePlot, OKABE_ITO as C } from "./plot.js";

const $ = (id) => document.getElementById(id);

/** Everything the page knows; tests read it as window.frothView. */
const view = {
  mode: null, runs: [], run: null, snapshots: [], index: 0, rows: [], summary: null,
  frame: null, stats: null, scale: null, playing: false, colour: "bubble", walls: true,
};
window.frothView = view;
const frameCache = new Map();

function showError(message) { $("error").textContent = message || ""; }

async function fetchOk(url, options) {
  const r = await fetch(url, options);
  if (!r.ok) {
    let text = `${r.status} ${r.statusText}`;
    try { const j = await r.json(); if (j.error) text = j.error; } catch { /* not JSON */ }
    const e = new Error(text); e.status = r.status; throw e;
  }
  return r;
}
const getJson = async (url) => (await fetchOk(url)).json();
const getText = async (url) => (await fetchOk(url)).text();

/** Rows of a CSV that may still be growing: only whole lines; numbers where they parse. */
function parseCsv(text) {
  const end = text.lastIndexOf("\n");
  const lines = (end < 0 ? "" : text.slice(0, end)).split("\n").filter((l) => l.length);
  if (lines.length === 0) return [];
  const names = lines[0].split(",");
  return lines.slice(1).map((line) => {
    const f = line.split(",");
    const row = {};
    names.forEach((n, i) => {
      const v = f[i] ?? "";
      row[n] = v === "" ? NaN : (Number.isNaN(Number(v)) ? v : Number(v));
    });
    return row;
  });
}

const fmt = (v, digits = 4) => (v == null || !Number.isFinite(v) ? "–" : Number(v).toPrecision(digits));
const col = (rows, key) => rows.map((r) => (typeof r[key] === "number" ? r[key] : NaN));

// ---------------------------------------------------------------- the foam canvas

function fitScale(frame) {
  const wrap = $("foam-wrap");
  const w = Math.max(200, wrap.clientWidth - 4);
  const h = Math.max(200, window.innerHeight * 0.68);
  return Math.max(1, Math.min(12, Math.floor(Math.min(w / frame.width, h / frame.height))));
}

function targetArea() {
  const r = view.run;
  if (r && r.targets === "uniform" && Number.isFinite(r.bubble_area)) return [r.bubble_area, `area / target (${r.bubble_area} sites)`];
  const mean = view.stats ? view.stats.meanArea : 1;
  return [mean, `area / mean bubble area (${mean.toFixed(1)} sites)`];
}

function redrawFoam() {
  const frame = view.frame;
  if (!frame) return;
  const scale = view.scale ?? fitScale(frame);
  $("zoom-level").textContent = `${scale}×`;
  const [target, text] = targetArea();
  drawFoam($("foam"), frame, { scale, mode: view.colour, walls: view.walls, stats: view.stats, target });
  $("legend").replaceChildren(...legend(view.colour, text).map(([colour, label]) => {
    const s = document.createElement("span");
    if (colour) { const sw = document.createElement("span"); sw.className = "sw"; sw.style.background = colour; s.append(sw); }
    s.append(label);
    return s;
  }));
  $("bubbles").textContent = view.stats ? view.stats.bubbles : "–";
}

function setFrame(frame) {
  view.frame = frame;
  const periodic = (view.run && view.run.boundary_y === "periodic") || view.periodicY;
  view.stats = foamStats(frame, !!periodic, view.colour === "sides");
  redrawFoam();
}

// ---------------------------------------------------------------- run mode: the player

async function loadSnapshot(i) {
  const s = view.snapshots[i];
  const key = `${view.run.index}/${s.name}`;
  if (!frameCache.has(key)) {
    const buffer = await (await fetchOk(`/api/run/${view.run.index}/snapshot/${s.name}`)).arrayBuffer();
    frameCache.set(key, parseNpy(buffer));
    if (frameCache.size > 200) frameCache.delete(frameCache.keys().next().value);
  }
  return frameCache.get(key);
}

/** The row measured at `mcs` (the last of them, as the summary takes the last row). */
function rowAt(mcs) {
  let found = null;
  for (const r of view.rows) { if (r.mcs === mcs) found = r; else if (r.mcs > mcs) break; }
  return found;
}

let showing = 0;
async function show(i) {
  if (view.snapshots.length === 0) return;
  i = Math.max(0, Math.min(view.snapshots.length - 1, i));
  view.index = i;
  $("scrub").value = i;
  const s = view.snapshots[i];
  const ticket = ++showing;
  const frame = await loadSnapshot(i);
  if (ticket !== showing) return; // a later request won
  setFrame(frame);
  $("mcs").textContent = s.mcs;
  $("snap-pos").textContent = `snapshot ${i + 1} / ${view.snapshots.length}`;
  const row = rowAt(s.mcs);
  const e = row ? row.eccentricity : NaN;
  $("ecc").textContent = Number.isFinite(e) ? e.toFixed(6) : (row ? "no cavity" : "–");
  $("ecc").dataset.value = Number.isFinite(e) ? String(e) : "";
  drawPlots();
  // Fetch the next one ahead, so that playing does not stutter.
  if (i + 1 < view.snapshots.length) loadSnapshot(i + 1).catch(() => {});
}

let timer = null;
function setPlaying(on) {
  view.playing = on;
  $("play").textContent = on ? "⏸ Pause" : "▶ Play";
  clearTimeout(timer);
  if (on) tick();
}
async function tick() {
  if (!view.playing) return;
  if (view.index >= view.snapshots.length - 1) { setPlaying(false); return; }
  const started = performance.now();
  await show(view.index + 1);
  const wait = 1000 / Number($("speed").value) - (performance.now() - started);
  timer = setTimeout(tick, Math.max(0, wait));
}

// ---------------------------------------------------------------- plots

/** The default relaxation fit of the summary (the one its top-level τ repeats). */
function defaultFit(summary) {
  if (!summary) return null;
  const fits = [summary.relaxation_half_cycle, summary.relaxation_integer_cycle].filter(Boolean);
  return fits.find((f) => f.tau_mcs != null && f.tau_mcs === summary.tau_mcs) || fits.find((f) => f.rate_per_mcs != null) || null;
}

const plotClicks = new Map();
function plot(id, spec) {
  const canvas = $(id);
  if (canvas.hidden) return;
  plotClicks.set(id, linePlot(canvas, spec));
}

function drawPlots() {
  const rows = view.rows;
  const x = col(rows, "mcs");
  const cursor = view.mode === "live" ? null : (view.snapshots[view.index] || {}).mcs;
  const lne = col(rows, "eccentricity").map((e) => (e > 0 ? Math.log(e) : NaN));
  const series = [{ x, y: lne, colour: C.blue, label: "ln e" }];
  let title = "ln e — cavity eccentricity";
  let band = null;
  const fit = view.mode === "live" ? null : defaultFit(view.summary);
  if (fit && fit.e0 > 0 && fit.rate_per_mcs != null && fit.window_start_mcs != null) {
    const [a, b] = [fit.window_start_mcs, fit.window_end_mcs];
    series.push({ x: [a, b], y: [a, b].map((t) => Math.log(fit.e0) - fit.rate_per_mcs * t), colour: C.vermillion, dash: [6, 4], width: 2, label: `fit (${fit.points.replace("_", " ")})` });
    band = [a, b];
    const s = view.summary;
    title += s.tau_cycles != null ? `   τ = ${fmt(s.tau_cycles, 3)} cycles, R² = ${fmt(s.r2, 3)}` : "   (no decay over the fit window)";
  }
  plot("plot-lne", { title, series, cursor, band, xLabel: "MCS", yLabel: "ln e" });
  plot("plot-area", { title: "cavity area", series: [{ x, y: col(rows, "cavity_area"), colour: C.green }], cursor, xLabel: "MCS", yLabel: "sites" });
  plot("plot-energy", { title: "energy H", series: [{ x, y: col(rows, "energy"), colour: C.purple }], cursor, xLabel: "MCS", yLabel: "H" });
  plot("plot-t1", { title: "T1 per row — bubble pairs that lost or gained a wall", series: [{ x, y: col(rows, "t1"), colour: C.orange }], cursor, xLabel: "MCS", yLabel: "pairs" });
  plot("plot-angle", { title: "shear angle", series: [{ x, y: col(rows, "shear_angle_deg"), colour: C.sky }], cursor, xLabel: "MCS", yLabel: "degrees" });
  plot("plot-temp", { title: "temperature of the rows (protocol: its hot phase's)", series: [{ x, y: col(rows, "temperature"), colour: C.vermillion, step: true }], cursor, xLabel: "MCS", yLabel: "T" });
}

function nearestSnapshot(mcs) {
  let best = 0;
  view.snapshots.forEach((s, i) => { if (Math.abs(s.mcs - mcs) < Math.abs(view.snapshots[best].mcs - mcs)) best = i; });
  return best;
}

// ---------------------------------------------------------------- run mode: list, details, polling

function runCells(r) {
  const name = r.name.split("/").filter(Boolean).slice(-1)[0] || r.name;
  const state = r.complete ? "complete" : "running";
  return [[name, r.name], [fmt(r.temperature, 3)], [fmt(r.max_angle_deg, 3)], [fmt(r.tau_cycles, 3)], [fmt(r.r2, 3)], [fmt(r.eccentricity_final, 4)], [r.complete ? "✓" : "…", r.complete ? "complete (meta.json written)" : "incomplete: still running, or stopped", `state-${state}`]];
}

function renderRuns() {
  const body = $("runs").tBodies[0];
  body.replaceChildren(...view.runs.map((r) => {
    const tr = document.createElement("tr");
    tr.dataset.index = r.index;
    if (view.run && view.run.index === r.index) tr.className = "selected";
    for (const [text, title, cls] of runCells(r)) {
      const td = document.createElement("td");
      td.textContent = text;
      if (title) td.title = title;
      if (cls) td.className = cls;
      tr.append(td);
    }
    tr.addEventListener("click", () => selectRun(r.index));
    return tr;
  }));
}

function renderSummary(summary) {
  const box = $("summary");
  if (!summary) { box.textContent = "No summary.json yet (the run has not finished)."; return; }
  const f = (v, d = 5) => (v == null ? "–" : typeof v === "number" ? fmt(v, d) : String(v));
  const pm = (v, e, d) => (v == null ? "–" : `${fmt(v, d)}${e != null ? ` ± ${fmt(e, 2)}` : ""}`);
  const entries = [
    ["protocol", summary.protocol], ["seed", summary.seed], ["cycles", summary.cycles], ["MCS", summary.mcs],
    ["e initial → final", `${f(summary.eccentricity_initial)} → ${f(summary.eccentricity_final)}`],
    ["τ (MCS)", pm(summary.tau_mcs, summary.tau_stderr_mcs, 5)], ["τ (cycles)", f(summary.tau_cycles)], ["R²", f(summary.r2, 4)],
    ["ln e drop", f(summary.log_e_drop)], ["cavity area initial → final", `${summary.cavity_area_initial} → ${summary.cavity_area_final}`],
    ["bubbles alive (fragmented)", `${summary.bubbles_alive_final} (${summary.bubbles_fragmented_final})`],
    ["T1 total (per sub-step)", `${summary.t1_total} (${f(summary.t1_per_substep, 3)})`], ["energy final", f(summary.energy_final, 7)],
    ["strain final", f(summary.strain_final)],
  ];
  const table = document.createElement("table");
  for (const [k, v] of entries) {
    const tr = table.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = v == null ? "–" : String(v);
  }
  const raw = document.createElement("details");
  raw.innerHTML = "<summary>summary.json</summary>";
  const pre = document.createElement("pre");
  pre.textContent = JSON.stringify(summary, null, 2);
  raw.append(pre);
  box.replaceChildren(table, raw);
}

async function loadRunData(first) {
  const run = view.run;
  const base = `/api/run/${run.index}`;
  const [snaps, ts] = await Promise.all([getJson(`${base}/snapshots`), getText(`${base}/timeseries`).catch(() => "")]);
  if (view.run !== run) return;
  const atEnd = view.index >= view.snapshots.length - 1;
  const grew = snaps.length !== view.snapshots.length;
  view.snapshots = snaps;
  view.rows = parseCsv(ts);
  // Runs whose files were pruned (only tables kept) say so instead of showing empty panels.
  $("no-snapshots").hidden = view.mode === "live" || snaps.length > 0;
  $("no-rows").hidden = view.mode === "live" || view.rows.length > 0;
  $("scrub").max = Math.max(0, snaps.length - 1);
  if (first) {
    const [summary, config] = await Promise.all([getJson(`${base}/summary`).catch(() => null), getText(`${base}/config`).catch(() => "")]);
    view.summary = summary;
    renderSummary(summary);
    $("config").textContent = config;
    await show(0);
  } else if (grew && atEnd && !view.playing) {
    await show(snaps.length - 1); // following a run as it goes
  } else {
    drawPlots();
  }
  if (!first && !run.complete) {
    // It may have finished since: its list entry and summary say so.
    view.runs = await getJson("/api/runs");
    const now = view.runs[run.index];
    if (now && now.complete) {
      view.run = now;
      view.summary = await getJson(`${base}/summary`).catch(() => null);
      renderSummary(view.summary);
      drawPlots();
    }
    renderRuns();
  }
}

async function selectRun(index) {
  setPlaying(false);
  view.run = view.runs[index];
  view.snapshots = []; view.rows = []; view.index = 0; view.summary = null;
  $("run-title").textContent = view.run.name;
  history.replaceState(null, "", `#run=${index}`);
  renderRuns();
  try { await loadRunData(true); showError(""); } catch (e) { showError(`cannot load ${view.run.name}: ${e.message}`); }
}

async function startRuns() {
  $("runs-panel").hidden = false;
  $("mode-badge").textContent = "runs";
  view.runs = await getJson("/api/runs");
  renderRuns();
  const m = /run=(\d+)/.exec(location.hash);
  const first = m && Number(m[1]) < view.runs.length ? Number(m[1]) : 0;
  if (view.runs.length) await selectRun(first);
  // A run still going gains rows and snapshots: look again every 2 s.
  setInterval(async () => {
    if (!view.run || view.run.complete) return;
    try { await loadRunData(false); showError(""); } catch (e) { showError(e.message); }
  }, 2000);
}

// ---------------------------------------------------------------- live mode

/** The live page's state; tests read it as window.frothLive. Dropped: frames the server made that this page never fetched. */
const live = { state: null, rows: [], framesDrawn: 0, fps: 0, dropped: 0, generation: null, frameMcs: null, pending: null };
window.frothLive = live;

async function post(action, body) {
  const msg = $("live-msg");
  try {
    const r = await fetchOk(`/api/live/${action}`, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body || {}) });
    const j = await r.json();
    msg.className = "msg";
    const said = { pause: "paused", resume: "running", step: "stepping to the next row", temperature: `T = ${body && body.temperature} from now on`, angle: `slid to θ = ${body && body.angle_deg}°` };
    msg.textContent = j.dir ? `saved as ${j.dir}` : said[action] || "done";
    return j;
  } catch (e) {
    msg.className = "msg bad";
    msg.textContent = e.message;
    return null;
  }
}

/** Fetches frames as fast as they come (each request waits for one newer than the last). */
async function frameLoop() {
  for (;;) {
    try {
      const url = live.generation == null ? "/api/live/frame" : `/api/live/frame?after=${live.generation}`;
      const r = await fetchOk(url);
      if (r.status === 200) {
        const gen = Number(r.headers.get("X-Froth-Generation"));
        const buffer = await r.arrayBuffer();
        if (live.generation != null && gen > live.generation + 1) live.dropped += gen - live.generation - 1;
        live.generation = gen;
        live.pending = { frame: parseNpy(buffer), mcs: Number(r.headers.get("X-Froth-Mcs")) };
      }
      showError("");
    } catch (e) {
      showError(`live: ${e.message}`);
      await new Promise((ok) => setTimeout(ok, 1000));
    }
  }
}

/** Draws the newest frame fetched, once per display refresh: frames in between are dropped. */
function drawLoop() {
  let count = 0, since = performance.now();
  const draw = () => {
    const p = live.pending;
    if (p) {
      live.pending = null;
      live.frameMcs = p.mcs;
      setFrame(p.frame);
      $("mcs").textContent = p.mcs;
      live.framesDrawn++;
      count++;
    }
    const now = performance.now();
    if (now - since >= 1000) {
      live.fps = (count * 1000) / (now - since);
      count = 0; since = now;
      $("live-fps").textContent = live.fps.toFixed(1);
      $("live-dropped").textContent = live.dropped;
    }
    requestAnimationFrame(draw);
  };
  requestAnimationFrame(draw);
}

let filled = false;
async function pollState() {
  try {
    const s = await getJson("/api/live/state");
    live.state = s;
    view.periodicY = s.periodic_y;
    $("live-mode").textContent = `${s.mode}${s.paused ? ", paused" : ""}${s.protocol_finished ? " (protocol done)" : ""}`;
    $("live-mcs").textContent = s.mcs;
    $("live-rate").textContent = s.mcs_per_second.toFixed(0);
    $("live-temp").textContent = fmt(s.temperature, 4);
    $("live-angle").textContent = `${fmt(s.angle_deg, 4)}°`;
    if (!filled) { $("temp").value = s.temperature; $("angle").value = +s.angle_deg.toFixed(3); filled = true; }
    $("live-pause").disabled = s.paused;
    $("live-resume").disabled = !s.paused;
  } catch (e) { showError(`live: ${e.message}`); }
}

async function pollRows() {
  try {
    const j = await getJson(`/api/live/rows?from=${live.rows.length}`);
    if (j.rows.length) {
      live.rows.push(...j.rows);
      view.rows = live.rows;
      const last = live.rows[live.rows.length - 1];
      $("ecc").textContent = Number.isFinite(last.eccentricity) ? last.eccentricity.toFixed(6) : "no cavity";
      $("snap-pos").textContent = `last row at MCS ${last.mcs}`;
      drawPlots();
    }
  } catch (e) { showError(`live: ${e.message}`); }
}

async function startLive() {
  view.mode = "live";
  document.body.classList.add("live");
  $("live-panel").hidden = false;
  $("plot-temp").hidden = false;
  $("mode-badge").textContent = "live";
  for (const id of ["first", "prev", "play", "next", "last", "scrub", "speed"]) { const el = $(id); (el.closest("label") || el).hidden = true; }
  $("summary").textContent = "A live simulation: Save writes it as a run directory (config, timeseries, snapshots, summary).";
  $("config").textContent = await getText("/api/live/config").catch(() => "");
  $("live-pause").onclick = () => post("pause");
  $("live-resume").onclick = () => post("resume");
  $("live-step").onclick = () => post("step");
  $("live-save").onclick = () => post("save");
  $("temp-form").onsubmit = (ev) => { ev.preventDefault(); post("temperature", { temperature: Number($("temp").value) }); };
  $("angle-form").onsubmit = (ev) => { ev.preventDefault(); post("angle", { angle_deg: Number($("angle").value) }); };
  await pollState();
  setInterval(pollState, 500);
  setInterval(pollRows, 1000);
  pollRows();
  frameLoop();
  drawLoop();
}

// ---------------------------------------------------------------- controls common to both

function wireControls() {
  $("scrub").addEventListener("input", () => { setPlaying(false); show(Number($("scrub").value)); });
  $("first").onclick = () => { setPlaying(false); show(0); };
  $("prev").onclick = () => { setPlaying(false); show(view.index - 1); };
  $("next").onclick = () => { setPlaying(false); show(view.index + 1); };
  $("last").onclick = () => { setPlaying(false); show(view.snapshots.length - 1); };
  $("play").onclick = () => {
    if (!view.playing && view.index >= view.snapshots.length - 1) view.index = -1;
    setPlaying(!view.playing);
  };
  $("colour").onchange = () => { view.colour = $("colour").value; if (view.frame) setFrame(view.frame); };
  $("walls").onchange = () => { view.walls = $("walls").checked; redrawFoam(); };
  const zoom = (d) => { if (!view.frame) return; view.scale = Math.max(1, Math.min(16, (view.scale ?? fitScale(view.frame)) + d)); redrawFoam(); };
  $("zoom-in").onclick = () => zoom(1);
  $("zoom-out").onclick = () => zoom(-1);
  $("zoom-fit").onclick = () => { view.scale = null; redrawFoam(); };
  window.addEventListener("resize", () => { redrawFoam(); drawPlots(); });
  for (const c of document.querySelectorAll("canvas.plot")) {
    c.addEventListener("click", (ev) => {
      const toX = plotClicks.get(c.id);
      if (!toX || view.mode === "live" || !view.snapshots.length) return;
      const mcs = toX(ev.offsetX);
      if (mcs != null) { setPlaying(false); show(nearestSnapshot(mcs)); }
    });
  }
  document.addEventListener("keydown", (ev) => {
    if (view.mode === "live" || ev.target.tagName === "INPUT" || ev.target.tagName === "SELECT") return;
    const keys = { ArrowLeft: () => show(view.index - 1), ArrowRight: () => show(view.index + 1), Home: () => show(0), End: () => show(view.snapshots.length - 1), " ": () => $("play").click() };
    if (keys[ev.key]) { ev.preventDefault(); if (ev.key !== " ") setPlaying(false); keys[ev.key](); }
  });
}

async function main() {
  wireControls();
  try {
    const info = await getJson("/api/info");
    view.mode = info.mode;
    document.title = `froth view ${info.version}`;
    if (info.mode === "live") await startLive(); else await startRuns();
  } catch (e) { showError(e.message); }
}
main();
