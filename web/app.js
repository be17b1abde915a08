// froth view's page: the runs, grouped by kind and sweep, in sortable tables; a foam player over
// a run's snapshots; the figures the library's catalogue lists for the run (the ones `froth plot`
// draws), with a cursor tied to the player; sweeps at a glance; the config and summary — or, live,
// the simulation's latest frame, its controls and its timeseries figure as it grows.

import { parseNpy } from "./npy.js";
import { drawFoam, foamStats, legend, sliceOf } from "./foam.js";
import { drawFlow } from "./flow.js";
import { linePlot, TOL_MUTED } from "./plot.js";

const $ = (id) => document.getElementById(id);

/** Everything the page knows; tests read it as window.frothView. */
const view = {
  mode: null, runs: [], run: null, loading: false, snapshots: [], index: 0, rows: [], summary: null, summaryText: null,
  catalogue: null, sweeps: [], sweep: null,
  frame: null, stats: null, flow: [], scale: null, playing: false, colour: "bubble", walls: true,
  // A 3D run: the snapshot's whole (D, H, W) lattice, and the slice shown (plane, position;
  // null: the middle).
  solid: null, plane: "xy", depthAt: null,
  // Set once the colour is picked by hand: until then a typed run opens coloured by type.
  colourChosen: false,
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
// ---------------------------------------------------------------- JSON, numbers as written

const INTEGER = /^-?\d+$/;

/** Whether this browser's JSON.parse hands revivers the literal's source text (ES2025). */
const JSON_SOURCE = (() => {
  try {
    let seen = null;
    JSON.parse("[12345678901234567890]", (k, v, context) => { if (k === "0") seen = context && context.source; return v; });
    return seen === "12345678901234567890";
  } catch { return false; }
})();

/**
 * `text` with every integer literal outside a string that is not a safe integer put in quotes.
 * String literals are skipped whole, escapes included, so digits inside them are never touched;
 * numbers with a fraction or an exponent stay numbers.
 */
function quoteBigIntegers(text) {
  let out = "", last = 0, i = 0;
  const n = text.length;
  while (i < n) {
    const c = text.charCodeAt(i);
    if (c === 34) { // a string: to its closing quote; a backslash takes the next character with it
      i++;
      while (i < n) {
        const d = text.charCodeAt(i);
        if (d === 92) i += 2; else { i++; if (d === 34) break; }
      }
    } else if (c === 45 || (c >= 48 && c <= 57)) { // a number literal
      let j = i + 1;
      for (; j < n; j++) {
        const d = text.charCodeAt(j);
        if (!((d >= 48 && d <= 57) || d === 46 || d === 101 || d === 69 || d === 43 || d === 45)) break;
      }
      const literal = text.slice(i, j);
      if (INTEGER.test(literal) && !Number.isSafeInteger(Number(literal))) { out += `${text.slice(last, i)}"${literal}"`; last = j; }
      i = j;
    } else {
      i++;
    }
  }
  return out + text.slice(last);
}

/** JSON.parse, except that integers beyond 2^53 (u64 seeds, attempt counts) come back as their exact digits. */
function parseJson(text, scanner = !JSON_SOURCE) {
  if (scanner) return JSON.parse(quoteBigIntegers(text));
  return JSON.parse(text, (k, v, context) => (typeof v === "number" && !Number.isSafeInteger(v) && context && INTEGER.test(context.source) ? context.source : v));
}
window.frothJson = { parseJson, quoteBigIntegers, usesSource: JSON_SOURCE };

const getJson = async (url) => parseJson(await (await fetchOk(url)).text());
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

/** A number to `digits` significant digits; a string (an exact big integer, a word) as it is. */
const fmt = (v, digits = 4) => (typeof v === "string" ? v : v == null || !Number.isFinite(v) ? "–" : Number(v).toPrecision(digits));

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
  const types = (view.catalogue && view.catalogue.types) || null;
  drawFoam($("foam"), frame, { scale, mode: view.colour, walls: view.walls, stats: view.stats, target, types });
  const flowText = view.flow.length && $("flow").checked ? drawFlow($("foam"), view.flow, frame.height, scale) : "";
  const entries = legend(view.colour, text, types);
  if (flowText) entries.push(["", flowText]);
  $("legend").replaceChildren(...entries.map(([colour, label]) => {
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

/** Shows `frame`: a 2-D one as it is; a 3-D one as the slice the depth controls choose. */
function showSolid(frame) {
  const solid = frame.depth ? frame : null;
  view.solid = solid;
  $("depth-controls").hidden = !solid;
  if (!solid) { setFrame(frame); return; }
  const slice = sliceOf(solid, view.plane, view.depthAt ?? Math.floor([solid.depth, solid.height, solid.width][["xy", "xz", "yz"].indexOf(view.plane)] / 2));
  view.depthAt = slice.at;
  $("depth").max = slice.extent - 1;
  $("depth").value = slice.at;
  $("depth-pos").textContent = `${slice.held} = ${slice.at} / ${slice.extent - 1}`;
  setFrame(slice);
}

// ---------------------------------------------------------------- run mode: the player

async function loadSnapshot(i) {
  const s = view.snapshots[i];
  const key = `${view.run.index}/${s.name}`;
  if (!frameCache.has(key)) {
    const buffer = await (await fetchOk(`/api/run/${view.run.index}/snapshot/${s.name}`)).arrayBuffer();
    const frame = parseNpy(buffer);
    frameCache.set(key, frame);
    // A 3D lattice is W·H·D labels: keep a few, not 200.
    const keep = frame.depth ? 6 : 200;
    while (frameCache.size > keep) frameCache.delete(frameCache.keys().next().value);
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
  showSolid(frame);
  $("mcs").textContent = s.mcs;
  $("snap-pos").textContent = `snapshot ${i + 1} / ${view.snapshots.length}`;
  const row = rowAt(s.mcs);
  const e = row ? row.eccentricity : NaN;
  $("ecc").textContent = Number.isFinite(e) ? e.toFixed(6) : (row ? "no cavity" : "–");
  $("ecc").dataset.value = Number.isFinite(e) ? String(e) : "";
  drawPlots(true);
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

// ---------------------------------------------------------------- figures: the catalogue's panels

/** What each figure box (run, sweep) has drawn: its catalogue's shape and a canvas per chart panel. */
const boxes = new Map();

/** The shape of a catalogue: a box is rebuilt only when this changes, else its panels are redrawn. */
function shapeOf(cat) {
  return JSON.stringify([(cat.figures || []).map((f) => [f.name, f.kind, f.title, f.colouring, (f.panels || []).map((p) => p.title)]), cat.notes || []]);
}

function setColour(key) {
  if (![...$("colour").options].some((o) => o.value === key)) return;
  $("colour").value = key;
  view.colour = key;
  view.colourChosen = true;
  if (view.frame) setFrame(view.frame);
}

/**
 * Draws catalogue `cat` into `box`: its notes once, then each figure under its title — a chart's
 * panels on canvases, a pictures figure as a note whose button colours the player as it does.
 * opts: {cursor: the MCS the player shows (panels with x_is_mcs), seek: clicks seek the player,
 * noData: the sentence for a panel with no point yet}.
 */
function renderFigures(box, cat, opts, cursorOnly = false) {
  if (!cat) { box.replaceChildren(); boxes.delete(box.id); return; }
  const shape = shapeOf(cat);
  let drawn = boxes.get(box.id);
  if (!drawn || drawn.shape !== shape) {
    drawn = { shape, items: [] };
    const nodes = [];
    if ((cat.notes || []).length) {
      const ul = document.createElement("ul");
      ul.className = "notes";
      for (const n of cat.notes) { const li = document.createElement("li"); li.textContent = n; ul.append(li); }
      nodes.push(ul);
    }
    for (const f of cat.figures || []) {
      const div = document.createElement("div");
      div.className = `figure figure-${f.kind}`;
      div.dataset.figure = f.name;
      const h = document.createElement("h3");
      h.textContent = f.title;
      div.append(h);
      if (f.kind === "pictures") {
        const p = document.createElement("p");
        p.className = "pictures";
        const offered = (cat.colourings || []).find((c) => c.key === f.colouring);
        p.append(`froth plot draws these as pictures of the snapshots (${f.name}.png). `);
        if (offered && box.id === "figures") {
          const b = document.createElement("button");
          b.type = "button";
          b.className = "colouring";
          b.dataset.colouring = f.colouring;
          b.textContent = `show the foam ${offered.label}`;
          b.onclick = () => setColour(f.colouring);
          p.append(b);
        }
        div.append(p);
      } else {
        for (const panel of f.panels || []) {
          const canvas = document.createElement("canvas");
          canvas.className = "plot panel";
          canvas.dataset.figure = f.name;
          canvas.dataset.panel = panel.title;
          const item = { canvas, panel, toX: () => null };
          canvas.addEventListener("click", (ev) => {
            if (!drawn.opts.seek || !item.panel.x_is_mcs || !view.snapshots.length) return;
            const mcs = item.toX(ev.offsetX);
            if (mcs != null) { setPlaying(false); show(nearestSnapshot(mcs)); }
          });
          drawn.items.push(item);
          div.append(canvas);
        }
      }
      nodes.push(div);
    }
    if (!(cat.figures || []).length) {
      const p = document.createElement("p");
      p.className = "hint";
      p.textContent = "froth plot draws no figure for this.";
      nodes.push(p);
    }
    box.replaceChildren(...nodes);
    boxes.set(box.id, drawn);
  } else {
    const panels = (cat.figures || []).flatMap((f) => (f.kind === "pictures" ? [] : f.panels || []));
    panels.forEach((p, i) => { drawn.items[i].panel = p; });
  }
  drawn.opts = opts;
  drawItems(drawn, cursorOnly && drawn.left != null);
}

function drawItems(drawn, cursorOnly = false) {
  const { cursor, seek, noData } = drawn.opts;
  const draw = (item, minLeft) => {
    const p = item.panel;
    item.canvas.classList.toggle("empty", !!p.empty); // a sentence only: a short canvas
    const { toX, message, left } = linePlot(item.canvas, {
      title: p.title, xLabel: p.x_label, yLabel: p.y_label, logX: !!p.log_x, logY: !!p.log_y,
      series: p.series || [], empty: p.empty, noData, cursor: p.x_is_mcs ? cursor : null, minLeft,
    });
    item.toX = toX;
    item.left = left;
    item.canvas.classList.toggle("seek", !!(seek && p.x_is_mcs && !message));
    item.canvas.dataset.message = message || "";
    item.canvas.setAttribute("aria-label", message ? `${p.title}: ${message}` : p.title);
  };
  if (cursorOnly) { drawn.items.forEach((item) => { if (item.panel.x_is_mcs) draw(item, drawn.left); }); return; }
  drawn.items.forEach((item) => draw(item, drawn.left));
  // The panels' plot areas line up: all take the widest left margin any of them needs.
  const widest = Math.max(0, ...drawn.items.map((item) => item.left));
  if (widest !== (drawn.left || 0)) {
    drawn.left = widest;
    drawn.items.forEach((item) => { if (item.left && item.left !== widest) draw(item, widest); });
  }
}

/** The run's (or the live simulation's) figures, the cursor at the snapshot shown (cursorOnly: only the panels against MCS). */
function drawPlots(cursorOnly = false) {
  const live = view.mode === "live";
  const going = live || (view.run && !view.run.complete);
  renderFigures($("figures"), view.catalogue, {
    cursor: live ? null : (view.snapshots[view.index] || {}).mcs,
    seek: !live,
    noData: going ? "waiting for the first measurement" : "no points to draw",
  }, cursorOnly);
}

function nearestSnapshot(mcs) {
  let best = 0;
  view.snapshots.forEach((s, i) => { if (Math.abs(s.mcs - mcs) < Math.abs(view.snapshots[best].mcs - mcs)) best = i; });
  return best;
}

/** The colour <select>: the colourings the catalogue offers (the three foam.js draws when it names none). */
function fillColourings(cat) {
  const offered = cat && cat.colourings && cat.colourings.length ? cat.colourings
    : [{ key: "bubble", label: "by bubble" }, { key: "sides", label: "by number of sides" }, { key: "area", label: "by area / target" }];
  const select = $("colour");
  const now = [...select.options].map((o) => `${o.value}=${o.textContent}`).join("|");
  if (now !== offered.map((c) => `${c.key}=${c.label}`).join("|")) {
    select.replaceChildren(...offered.map((c) => { const o = document.createElement("option"); o.value = c.key; o.textContent = c.label; return o; }));
  }
  const byType = !view.colourChosen && offered.some((c) => c.key === "type");
  const key = byType ? "type" : offered.some((c) => c.key === view.colour) ? view.colour : offered[0].key;
  select.value = key;
  if (key !== view.colour) { view.colour = key; if (view.frame) setFrame(view.frame); }
}

// ---------------------------------------------------------------- run mode: the list of runs

/** Per table (group and kind): the column sorted by and its direction (1 or -1). */
const sortBy = new Map();

/** Sort order of column values: numbers numerically, then strings lexically; null always last. */
function compareValues(a, b, dir) {
  const none = (v) => v == null || (typeof v === "number" && !Number.isFinite(v));
  if (none(a) || none(b)) return none(a) - none(b);
  const rank = (v) => (typeof v === "number" ? 0 : 1);
  if (rank(a) !== rank(b)) return (rank(a) - rank(b)) * dir;
  if (typeof a === "number") return (a - b) * dir;
  const [sa, sb] = [String(a), String(b)];
  return (sa < sb ? -1 : sa > sb ? 1 : 0) * dir;
}

function runGroups(runs) {
  const groups = new Map();
  for (const r of runs) {
    const key = `${r.group ?? ""}|${r.kind ?? ""}`;
    if (!groups.has(key)) groups.set(key, { key, group: r.group ?? null, label: r.kind_label || r.kind || "runs", runs: [] });
    groups.get(key).runs.push(r);
  }
  return [...groups.values()];
}

/** The run's directory name (its path is the cell's tooltip, the group's the heading's). */
const runName = (r) => r.name.split("/").filter(Boolean).slice(-1)[0] || r.name;

function renderRuns() {
  const tables = runGroups(view.runs).map((g) => {
    const section = document.createElement("section");
    section.className = "run-group";
    section.dataset.group = g.key;
    const h = document.createElement("h3");
    h.textContent = `${g.group ? `${g.group} — ` : ""}${g.label}, ${g.runs.length} run${g.runs.length === 1 ? "" : "s"}`;
    const columns = [
      { key: "", label: "run", title: "run directory", value: (r) => r.name },
      ...(g.runs[0].columns || []).map((c) => ({ key: c.key, label: c.label, title: c.title, value: (r) => ((r.columns || []).find((x) => x.key === c.key) || {}).value ?? null, text: (r) => ((r.columns || []).find((x) => x.key === c.key) || {}).text ?? "–" })),
      { key: "done", label: "done", title: "✓ complete; … incomplete (running, or stopped)", value: (r) => (r.complete ? 1 : 0) },
    ];
    const order = sortBy.get(g.key);
    let runs = g.runs;
    if (order) {
      const c = columns.find((x) => x.key === order.key);
      if (c) runs = [...runs].sort((a, b) => compareValues(c.value(a), c.value(b), order.dir) || a.index - b.index);
    }
    const table = document.createElement("table");
    table.className = "runs-table";
    const head = table.createTHead().insertRow();
    for (const c of columns) {
      const th = document.createElement("th");
      th.textContent = c.label + (order && order.key === c.key ? (order.dir > 0 ? " ▲" : " ▼") : "");
      th.title = `${c.title} (click to sort)`;
      th.dataset.key = c.key;
      th.onclick = () => {
        const now = sortBy.get(g.key);
        sortBy.set(g.key, { key: c.key, dir: now && now.key === c.key ? -now.dir : 1 });
        renderRuns();
      };
      head.append(th);
    }
    const body = table.createTBody();
    for (const r of runs) {
      const tr = body.insertRow();
      tr.dataset.index = r.index;
      if (view.run && view.run.index === r.index) tr.className = "selected";
      const name = tr.insertCell();
      name.textContent = runName(r);
      name.title = r.name;
      for (const c of columns.slice(1, -1)) tr.insertCell().textContent = c.text(r);
      const done = tr.insertCell();
      done.textContent = r.complete ? "✓" : "…";
      done.title = r.complete ? "complete (meta.json written)" : "incomplete: still running, or stopped";
      done.className = r.complete ? "state-complete" : "state-running";
      tr.addEventListener("click", () => selectRun(r.index));
    }
    const wrap = document.createElement("div");
    wrap.className = "table-wrap";
    wrap.append(table);
    section.append(h, wrap);
    return section;
  });
  $("runs").replaceChildren(...tables);
}

// ---------------------------------------------------------------- run mode: details, polling

function renderSummary(summary, text) {
  const box = $("summary");
  if (!summary) { box.textContent = "No summary.json yet (the run has not finished)."; return; }
  const f = (v, d = 5) => (v == null ? "–" : fmt(v, d));
  const pm = (v, e, d) => (v == null ? "–" : `${fmt(v, d)}${e != null ? ` ± ${fmt(e, 2)}` : ""}`);
  const s = summary, foam = s.foam || null, rh = s.rheology || null, d = s.bubble_diffusion || null;
  const kind = view.run && view.run.kind;
  const cavity = kind === "study" || kind == null || (s.cavity_area_initial ?? 0) > 0;
  const entries = [["protocol", s.protocol], ["seed", s.seed], ["cycles", s.cycles || null], ["MCS", s.mcs]];
  if (cavity) {
    entries.push(
      ["e initial → final", `${f(s.eccentricity_initial)} → ${f(s.eccentricity_final)}`],
      ["τ (MCS)", pm(s.tau_mcs, s.tau_stderr_mcs, 5)], ["τ (cycles)", f(s.tau_cycles)], ["R²", f(s.r2, 4)],
      ["ln e drop", f(s.log_e_drop)], ["cavity area initial → final", `${s.cavity_area_initial} → ${s.cavity_area_final}`]);
  }
  if (foam && kind === "coarsening") {
    const g = foam.growth_mean_area;
    entries.push(["bubbles first → last", `${foam.bubbles_initial} → ${foam.bubbles_final}`],
      ["Ā exponent α", g ? pm(g.alpha, g.alpha_stderr, 4) : "–"], ["μ₂ final", f(foam.mu2_final, 4)],
      ["von Neumann k", pm(foam.von_neumann_k, foam.von_neumann_k_stderr, 4)]);
  }
  if (rh) {
    entries.push(["strain reached γ", f(rh.strain_sheared, 4)], ["modulus G", pm(rh.modulus, rh.modulus_stderr, 4)],
      ["yield strain", pm(rh.yield_strain, rh.yield_strain_stderr, 4)], ["plateau stress", pm(rh.plateau_stress, rh.plateau_stress_stderr, 4)]);
  }
  if (d) entries.push(["bubble diffusion D", pm(d.diffusion, d.diffusion_stderr, 4)], ["MSD exponent", f(d.exponent, 3)]);
  entries.push(
    ["bubbles alive (fragmented)", `${s.bubbles_alive_final} (${s.bubbles_fragmented_final})`],
    ["T1 total (per sub-step)", `${s.t1_total} (${f(s.t1_per_substep, 3)})`], ["energy final", f(s.energy_final, 7)]);
  if (!rh) entries.push(["strain final", f(s.strain_final)]);
  const table = document.createElement("table");
  for (const [k, v] of entries) {
    if (v === undefined || v === null) continue;
    const tr = table.insertRow();
    tr.insertCell().textContent = k;
    const td = tr.insertCell();
    td.textContent = String(v);
    if (k === "seed") td.id = "summary-seed";
  }
  const raw = document.createElement("details");
  raw.innerHTML = "<summary>summary.json</summary>";
  const pre = document.createElement("pre");
  pre.id = "summary-raw";
  pre.textContent = text; // as fetched: every digit as the file has it
  raw.append(pre);
  box.replaceChildren(table, raw);
}

async function loadSummary(base) {
  const text = await getText(`${base}/summary`).catch(() => null);
  view.summaryText = text;
  try { view.summary = text == null ? null : parseJson(text); } catch { view.summary = null; }
  renderSummary(view.summary, text);
}

/** The run's catalogue; a server that cannot give it says why in the notes, and the rest still loads. */
const getFigures = (base) => getJson(`${base}/figures`)
  .catch((e) => ({ figures: [], colourings: [], notes: [`cannot read the run's figures: ${e.message}`] }));

async function loadRunData(first) {
  const run = view.run;
  const base = `/api/run/${run.index}`;
  const [snaps, ts, cat, flow] = await Promise.all([
    getJson(`${base}/snapshots`), getText(`${base}/timeseries`).catch(() => ""), getFigures(base),
    getText(`${base}/flow`).catch(() => "")]);
  if (view.run !== run) return;
  view.flow = flow ? parseCsv(flow) : [];
  $("flow-toggle").hidden = view.flow.length === 0;
  const atEnd = view.index >= view.snapshots.length - 1;
  const grew = snaps.length !== view.snapshots.length;
  view.snapshots = snaps;
  view.rows = parseCsv(ts);
  view.catalogue = cat;
  fillColourings(cat);
  // Runs whose files were pruned (only tables kept) say so instead of showing an empty player.
  $("no-snapshots").hidden = view.mode === "live" || snaps.length > 0;
  $("scrub").max = Math.max(0, snaps.length - 1);
  if (first) {
    const [, config] = await Promise.all([loadSummary(base), getText(`${base}/config`).catch(() => "")]);
    $("config").textContent = config;
    if (snaps.length) await show(0); else drawPlots();
  } else if (grew && atEnd && !view.playing) {
    await show(snaps.length - 1); // following a run as it goes
    drawPlots(); // show() redraws only the cursor: the new rows go on every panel
  } else {
    drawPlots();
  }
  if (!first && !run.complete) {
    // It may have finished since: its list entry, summary and figures say so.
    view.runs = await getJson("/api/runs");
    const now = view.runs[run.index];
    if (now && now.complete) {
      view.run = now;
      view.catalogue = await getFigures(base);
      await loadSummary(base);
      drawPlots();
    }
    renderRuns();
  }
}

async function selectRun(index) {
  setPlaying(false);
  view.run = view.runs[index];
  view.snapshots = []; view.rows = []; view.flow = []; view.index = 0; view.summary = null; view.summaryText = null; view.catalogue = null;
  $("run-title").textContent = view.run.name;
  history.replaceState(null, "", `#run=${index}`);
  renderRuns();
  const run = view.run;
  view.loading = true; // tests wait for it to clear: the run's first snapshot, figures and summary are shown
  try { await loadRunData(true); showError(""); } catch (e) { showError(`cannot load ${view.run.name}: ${e.message}`); }
  if (view.run === run) view.loading = false;
}

// ---------------------------------------------------------------- run mode: sweeps at a glance

const shortKey = (key, keys) => {
  const last = key.split(".").slice(-1)[0];
  return keys.filter((k) => k.split(".").slice(-1)[0] === last).length > 1 ? key : last;
};

function fillSelect(select, values, labels = values) {
  const keep = select.value;
  select.replaceChildren(...values.map((v, i) => { const o = document.createElement("option"); o.value = v; o.textContent = labels[i]; return o; }));
  if (values.includes(keep)) select.value = keep;
}

function selectSweep(i) {
  const sw = view.sweeps[i];
  view.sweep = sw;
  fillSelect($("sweep-x"), sw.keys);
  const q = sw.quantities;
  fillSelect($("sweep-q"), q);
  if (!q.includes($("sweep-q").dataset.chosen)) {
    const preferred = ["tau_cycles", "tau_mcs", "bubble_d", "yield_strain", "r2"].find((k) => q.includes(k));
    if (preferred) $("sweep-q").value = preferred;
  }
  $("sweep-runs").textContent = `${sw.rows.length} grid point${sw.rows.length === 1 ? "" : "s"}, ${sw.runs.length} run${sw.runs.length === 1 ? "" : "s"}`;
  drawSweep();
}

/** `<q>_mean` ± `<q>_se` against the chosen grid key, a series per combination of the other keys. */
function drawSweep() {
  const sw = view.sweep;
  if (!sw) return;
  const key = $("sweep-x").value, q = $("sweep-q").value;
  const others = sw.keys.filter((k) => k !== key);
  const xsAll = [...new Set(sw.rows.map((r) => r[key]).filter((v) => v != null))];
  const numeric = xsAll.every((v) => typeof v === "number");
  const categories = numeric ? null : xsAll.map(String);
  const xOf = (v) => (v == null ? NaN : numeric ? v : categories.indexOf(String(v)));
  const combos = new Map();
  for (const r of sw.rows) {
    const label = others.map((k) => `${shortKey(k, sw.keys)} = ${r[k] ?? "–"}`).join(", ");
    if (!combos.has(label)) combos.set(label, []);
    combos.get(label).push(r);
  }
  const series = [...combos].map(([label, rows], i) => {
    const sorted = [...rows].sort((a, b) => xOf(a[key]) - xOf(b[key]));
    return {
      label, colour: TOL_MUTED[i % TOL_MUTED.length], style: "line_markers", filled: i < TOL_MUTED.length,
      x: sorted.map((r) => xOf(r[key])), y: sorted.map((r) => r[`${q}_mean`]), err: sorted.map((r) => r[`${q}_se`]),
    };
  });
  const { message } = linePlot($("sweep-plot"), {
    title: `${q} (mean ± se over replicates)`, xLabel: key, yLabel: q, series,
    xTicks: categories ? categories.map((label, at) => ({ at, label })) : null,
    noData: `no grid point has a value of ${q}_mean yet`,
  });
  $("sweep-plot").dataset.message = message || "";
  $("sweep-plot").dataset.series = String(series.length);
  renderFigures($("sweep-figures"), sw.figures, { cursor: null, seek: false, noData: "no points to draw" });
}

async function loadSweeps() {
  view.sweeps = await getJson("/api/sweeps").catch(() => []);
  if (!Array.isArray(view.sweeps) || !view.sweeps.length) { view.sweeps = []; return; }
  $("sweeps-panel").hidden = false;
  fillSelect($("sweep-pick"), view.sweeps.map((s) => String(s.index)), view.sweeps.map((s) => s.name));
  $("sweep-pick").onchange = () => selectSweep(view.sweeps.findIndex((s) => String(s.index) === $("sweep-pick").value));
  $("sweep-x").onchange = drawSweep;
  $("sweep-figures-box").ontoggle = drawSweep; // canvases drawn while closed had no size
  $("sweep-q").onchange = () => { $("sweep-q").dataset.chosen = $("sweep-q").value; drawSweep(); };
  selectSweep(0);
}

async function startRuns() {
  $("runs-panel").hidden = false;
  $("mode-badge").textContent = "runs";
  view.runs = await getJson("/api/runs");
  renderRuns();
  await loadSweeps();
  const m = /run=(\d+)/.exec(location.hash);
  const first = m && Number(m[1]) < view.runs.length ? Number(m[1]) : 0;
  if (view.runs.length) await selectRun(first);
  // A run still going gains rows, snapshots and figures: look again every 2 s.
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
    }
  } catch (e) { showError(`live: ${e.message}`); }
}

/** The live timeseries figure, from the rows so far (the server builds it as `froth plot` would). */
async function pollFigures() {
  try {
    view.catalogue = await getJson("/api/live/figures");
    fillColourings(view.catalogue);
    drawPlots();
  } catch (e) { showError(`live: ${e.message}`); }
}

async function startLive() {
  view.mode = "live";
  document.body.classList.add("live");
  $("live-panel").hidden = false;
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
  setInterval(pollFigures, 1500);
  pollFigures();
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
  $("colour").onchange = () => { view.colour = $("colour").value; view.colourChosen = true; if (view.frame) setFrame(view.frame); };
  $("walls").onchange = () => { view.walls = $("walls").checked; redrawFoam(); };
  $("flow").onchange = () => redrawFoam();
  $("depth").addEventListener("input", () => { view.depthAt = Number($("depth").value); if (view.solid) showSolid(view.solid); });
  $("plane").onchange = () => { view.plane = $("plane").value; view.depthAt = null; if (view.solid) showSolid(view.solid); };
  const zoom = (d) => { if (!view.frame) return; view.scale = Math.max(1, Math.min(16, (view.scale ?? fitScale(view.frame)) + d)); redrawFoam(); };
  $("zoom-in").onclick = () => zoom(1);
  $("zoom-out").onclick = () => zoom(-1);
  $("zoom-fit").onclick = () => { view.scale = null; redrawFoam(); };
  window.addEventListener("resize", () => { redrawFoam(); drawPlots(); drawSweep(); });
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
