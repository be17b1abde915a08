// The browser test of `froth view` (issues 14 and 26): Debian's chromium, headless, driven by
// playwright-core. Usage: node view.mjs FROTH_BIN — see run.sh. Screenshots go to
// $FROTH_SCREENSHOTS (default target/browser-screenshots/). Exits non-zero on any failure.

import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, mkdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { chromium } from "playwright-core";

const froth = resolve(process.argv[2] || "target/release/froth");
const examples = resolve(new URL("../../examples", import.meta.url).pathname);
const shots = resolve(process.env.FROTH_SCREENSHOTS || "target/browser-screenshots");
mkdirSync(shots, { recursive: true });
const tmp = mkdtempSync(join(tmpdir(), "froth-browser-"));
const children = [];
const started = Date.now();

function fail(message) {
  throw new Error(message);
}

function step(message) {
  console.log(`[${((Date.now() - started) / 1000).toFixed(1)} s] ${message}`);
}

/** Starts `froth view ARGS` and resolves with its address once it prints it. */
function serve(args) {
  return new Promise((ok, bad) => {
    const child = spawn(froth, ["view", "--port", "0", ...args], { stdio: ["ignore", "pipe", "pipe"] });
    children.push(child);
    let out = "", err = "";
    const timer = setTimeout(() => bad(new Error(`froth view ${args.join(" ")} printed no address in 20 s; stderr: ${err}`)), 20000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = /at (http:\/\/\S+)/.exec(out);
      if (m) { clearTimeout(timer); ok({ url: m[1], child }); }
    });
    child.stderr.on("data", (d) => { err += d; });
    child.on("exit", (code) => { clearTimeout(timer); bad(new Error(`froth view exited (${code}) before serving: ${err}`)); });
  });
}

function stop(child) {
  if (child.exitCode === null) child.kill("SIGTERM");
}

/**
 * Opens `url` in `page`. The server is asked first from node, so that a failure says whether
 * froth view or the browser stalled; a navigation that stalls (seen once on a loaded CI machine,
 * 2026-12-22, the first page of the run) is tried again, three tries of 45 s each.
 */
async function open(page, url) {
  const answer = await fetch(url, { signal: AbortSignal.timeout(20000) }).catch((e) => fail(`froth view did not answer ${url} from node: ${e.message}`));
  if (!answer.ok) fail(`froth view answered ${url} with ${answer.status}`);
  await answer.arrayBuffer();
  for (let attempt = 1; ; attempt++) {
    try {
      await page.goto(url, { waitUntil: "load", timeout: 45000 });
      return;
    } catch (e) {
      if (attempt >= 3) fail(`the browser could not load ${url} in ${attempt} tries: ${e.message}`);
      step(`loading ${url} stalled (try ${attempt}: ${e.message.split("\n")[0]}); trying again`);
    }
  }
}

/** The colours on the foam canvas: how many pixels of the cavity's, how many distinct others. */
async function canvasColours(page) {
  return page.evaluate(() => {
    const c = document.getElementById("foam");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
      counts.set(k, (counts.get(k) || 0) + 1);
    }
    const cavity = (33 << 16) | (102 << 8) | 172;
    const wall = (35 << 16) | (35 << 8) | 45;
    let bubbles = 0;
    for (const [k, n] of counts) if (k !== cavity && k !== wall && n >= 4) bubbles++;
    return { width: c.width, height: c.height, cavityPixels: counts.get(cavity) || 0, wallPixels: counts.get(wall) || 0, bubbleColours: bubbles };
  });
}

async function finishedRun(browser) {
  let runDir = process.env.FROTH_BROWSER_RUN;
  if (!runDir) {
    runDir = join(tmp, "run");
    step("making a small finished run");
    execFileSync(froth, ["run", "--seed", "3", "--out", runDir,
      "--set", "foam.bubbles_x=10", "--set", "foam.bubbles_y=10", "--set", "cavity.area_ratio=6",
      "--set", "protocol.cycles=8", "--set", "protocol.hot_mcs=25", "--set", "protocol.cold_mcs=25"], { stdio: "inherit" });
  }
  const summary = JSON.parse(readFileSync(join(runDir, "summary.json"), "utf8"));
  const { url, child } = await serve([runDir]);
  step(`froth view serves ${url}`);
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on("pageerror", (e) => fail(`the page threw: ${e.message}`));
  await open(page, url);
  await page.waitForFunction(() => window.frothView && window.frothView.frame && document.getElementById("ecc").textContent !== "–", null, { timeout: 15000 });

  const colours = await canvasColours(page);
  step(`canvas ${colours.width}×${colours.height}: ${colours.cavityPixels} cavity pixels, ${colours.bubbleColours} bubble colours, ${colours.wallPixels} wall pixels`);
  if (colours.cavityPixels < 100) fail(`the cavity's colour is (nearly) absent from the canvas: ${colours.cavityPixels} pixels`);
  if (colours.bubbleColours < 50) fail(`only ${colours.bubbleColours} distinct bubble colours on the canvas (want ≥ 50)`);
  if (colours.wallPixels < 100) fail("no bubble walls drawn");

  // Scrub to the last snapshot with the keyboard, as a user would.
  const n = await page.evaluate(() => window.frothView.snapshots.length);
  await page.focus("#scrub");
  await page.keyboard.press("End");
  await page.waitForFunction((n) => document.getElementById("snap-pos").textContent === `snapshot ${n} / ${n}`, n, { timeout: 10000 });
  await page.waitForFunction(() => window.frothView.index === window.frothView.snapshots.length - 1);
  const shown = (await page.textContent("#ecc")).trim();
  const expected = summary.eccentricity_final;
  step(`last snapshot (${n}): e shown ${shown}, summary.json ${expected}`);
  // The page shows e to 6 decimals.
  if (!(Math.abs(Number(shown) - expected) <= 5e-7)) fail(`#ecc shows ${shown} at the last snapshot; summary.json's eccentricity_final is ${expected}`);
  const mcsShown = Number(await page.textContent("#mcs"));
  if (mcsShown !== summary.mcs) fail(`the last snapshot shows MCS ${mcsShown}, the run ended at ${summary.mcs}`);
  await page.screenshot({ path: join(shots, "view-run.png") });

  await page.selectOption("#colour", "sides");
  const sides = await canvasColours(page);
  if (sides.cavityPixels < 100 || sides.bubbleColours < 3) fail(`coloured by sides, the canvas has ${sides.bubbleColours} colours`);
  await page.screenshot({ path: join(shots, "view-run-sides.png") });
  await page.close();
  stop(child);
}

// ---------------------------------------------------------------- a typed run (issue 23)

/** The colours on the foam canvas, by "#rrggbb", with their pixel counts. */
async function canvasCounts(page) {
  return page.evaluate(() => {
    const c = document.getElementById("foam");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const counts = {};
    for (let i = 0; i < d.length; i += 4) {
      const k = "#" + [d[i], d[i + 1], d[i + 2]].map((v) => v.toString(16).padStart(2, "0")).join("");
      counts[k] = (counts[k] || 0) + 1;
    }
    return counts;
  });
}

const legendTexts = (page) => page.evaluate(() => [...document.querySelectorAll("#legend > span")].map((s) => s.textContent));

async function typedRun(browser) {
  // FROTH_BROWSER_TYPED=DIR (screenshots for the docs): a typed run made beforehand.
  let runDir = process.env.FROTH_BROWSER_TYPED;
  if (!runDir) {
    runDir = join(tmp, "typed");
    step("making a short cell-sorting run: types dark and light in the medium (examples/cell_sorting.toml, 300 MCS)");
    execFileSync(froth, ["run", join(examples, "cell_sorting.toml"), "--out", runDir,
      "--set", "protocol.mcs=300", "--set", "protocol.measurements=6"], { stdio: ["ignore", "ignore", "inherit"] });
  }
  const { url, child } = await serve([runDir]);
  step(`froth view (a typed run) serves ${url}`);
  const { json: cat } = await getJson(`${url.replace(/\/$/, "")}/api/run/0/figures`);
  if (!cat.types) fail("the typed run's catalogue has no types");
  const names = cat.types.names;
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on("pageerror", (e) => fail(`the page threw: ${e.message}`));
  await open(page, url);
  await page.waitForFunction(() => window.frothView && window.frothView.frame && !window.frothView.loading, null, { timeout: 15000 });
  // It opens coloured by type, the catalogue's first colouring.
  const options = await page.evaluate(() => [...document.getElementById("colour").options].map((o) => o.value));
  if (options[0] !== "type" || JSON.stringify(options) !== JSON.stringify(cat.colourings.map((c) => c.key))) fail(`colour options ${options}, the catalogue's ${cat.colourings.map((c) => c.key)}`);
  const colour = await page.evaluate(() => [document.getElementById("colour").value, window.frothView.colour]);
  if (colour[0] !== "type" || colour[1] !== "type") fail(`a typed run opens coloured ${colour}, not by type`);
  // The legend names every type, the medium first, each in its catalogue colour.
  const legend = await legendTexts(page);
  if (JSON.stringify(legend) !== JSON.stringify(names)) fail(`the type legend reads ${JSON.stringify(legend)}, the run's types are ${JSON.stringify(names)}`);
  const swatches = await page.evaluate(() => [...document.querySelectorAll("#legend span.sw")].map((s) => getComputedStyle(s).backgroundColor));
  const css = (h) => `rgb(${[1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16)).join(", ")})`;
  if (JSON.stringify(swatches) !== JSON.stringify(cat.types.colours.map(css))) fail(`legend swatches ${swatches}, the catalogue's colours ${cat.types.colours}`);
  // Every site is drawn in its type's colour: the canvas holds the walls' and the types' of the
  // cells present, and nothing else.
  const present = [...new Set(cat.types.cells)].map((k) => cat.types.colours[k]);
  const counts = await canvasCounts(page);
  const wall = "#23232d";
  const others = Object.keys(counts).filter((k) => k !== wall && !present.includes(k));
  if (others.length) fail(`coloured by type, the canvas has colours ${others} besides the types' ${present}`);
  for (const k of present) if (!(counts[k] > 100)) fail(`the colour ${k} of a type present has ${counts[k] || 0} pixels`);
  step(`typed run: types ${names.join(", ")}; legend ${JSON.stringify(legend)}; canvas ${present.map((k) => `${k} ${counts[k]}`).join(", ")}, walls ${counts[wall]}`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(shots, "types.png") });
  // Another colouring by hand: the cavity's entry is named as the run names its medium.
  await page.selectOption("#colour", "bubble");
  const bubbles = await legendTexts(page);
  if (bubbles[0] !== names[0]) fail(`coloured by bubble, the legend's first entry is ${bubbles[0]}, not the medium's name ${names[0]}`);
  if (Object.keys(await canvasCounts(page)).length < 50) fail("coloured by bubble, the typed run's canvas has fewer than 50 colours");
  await page.close();
  stop(child);
}

async function flowRun(browser) {
  // A short run of examples/obstacle_flow.toml: its flow.csv fields drawn over the foam.
  const runDir = join(tmp, "flow");
  step("making a short flow run round an obstacle (examples/obstacle_flow.toml, 1200 MCS)");
  execFileSync(froth, ["run", join(examples, "obstacle_flow.toml"), "--out", runDir,
    "--set", "protocol.mcs=1200", "--set", "flow.from_mcs=400"], { stdio: ["ignore", "ignore", "inherit"] });
  const boxes = readFileSync(join(runDir, "flow.csv"), "utf8").trim().split("\n").length - 1;
  const { url, child } = await serve([runDir]);
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on("pageerror", (e) => fail(`the page threw: ${e.message}`));
  await open(page, url);
  await page.waitForFunction(() => window.frothView && window.frothView.frame && !window.frothView.loading, null, { timeout: 15000 });
  const shown = await page.evaluate(() => [!document.getElementById("flow-toggle").hidden, window.frothView.flow.length]);
  if (!shown[0] || shown[1] !== boxes) fail(`flow run: toggle shown ${shown[0]}, ${shown[1]} boxes loaded, flow.csv has ${boxes}`);
  const withFields = await canvasCounts(page);
  const said = (await legendTexts(page)).find((t) => t.startsWith("arrows: mean velocity"));
  if (!said) fail(`flow run: the legend does not explain the arrows: ${JSON.stringify(await legendTexts(page))}`);
  // The arrows are drawn in near-black: switching the fields off takes those pixels away.
  const dark = (counts) => counts["#141414"] || 0;
  await page.click("#flow");
  const without = await canvasCounts(page);
  if (!(dark(withFields) > 50) || dark(without) !== 0) fail(`flow run: ${dark(withFields)} arrow pixels with the fields on, ${dark(without)} with them off`);
  step(`flow run: ${boxes} boxes; ${dark(withFields)} arrow pixels, none once off; legend "${said}"`);
  await page.click("#flow");
  await page.screenshot({ path: join(shots, "flow.png") });
  await page.close();
  stop(child);
}

// ---------------------------------------------------------------- the catalogue (issue 26)

const BIG_SEED = "442511062514212596"; // beyond 2^53: a double would turn it into 442511062514212608

/** A study run, a coarsening run (seed BIG_SEED), a steady-shear run and a small sweep, all short. */
function catalogueRuns() {
  // FROTH_BROWSER_KINDS=DIR (screenshots for the docs): DIR/study, DIR/coarsening (made with
  // the seed BIG_SEED), DIR/steady_shear and DIR/sweep, made beforehand from the examples.
  const given = process.env.FROTH_BROWSER_KINDS;
  if (given) {
    step(`the runs of ${given}`);
    return { study: join(given, "study"), coarsening: join(given, "coarsening"), shear: join(given, "steady_shear"), sweep: join(given, "sweep") };
  }
  const dirs = { study: join(tmp, "study"), coarsening: join(tmp, "coarsening"), shear: join(tmp, "steady_shear"), sweep: join(tmp, "sweep") };
  step("making a study, a coarsening, a steady-shear run and a sweep of 8 runs");
  const quiet = { stdio: ["ignore", "ignore", "pipe"] };
  execFileSync(froth, ["run", "--seed", "5", "--out", dirs.study, "--set", "foam.bubbles_x=10", "--set", "foam.bubbles_y=10",
    "--set", "cavity.area_ratio=6", "--set", "protocol.cycles=6", "--set", "protocol.hot_mcs=25", "--set", "protocol.cold_mcs=25"], quiet);
  execFileSync(froth, ["run", join(examples, "coarsening.toml"), "--seed", BIG_SEED, "--out", dirs.coarsening,
    "--set", "foam.width=96", "--set", "foam.height=96", "--set", "foam.bubbles=144", "--set", "protocol.mcs=400",
    "--set", "protocol.stop_bubbles=20", "--set", "protocol.measurements=12"], quiet);
  execFileSync(froth, ["run", join(examples, "steady_shear.toml"), "--out", dirs.shear, "--set", "foam.bubbles_x=8", "--set", "foam.bubbles_y=8",
    "--set", 'protocol.stages=[{ do = "hold", mcs = 60, measure_every = 20 }, { do = "snapshot" }, { do = "shear", rate = 0.002, mcs = 300, measure_every = 20 }]'], quiet);
  // examples/angle_sweep.toml, reduced: 2 angles × 2 cavity shapes (a string key) × 2 replicates.
  const file = join(tmp, "sweep.toml");
  writeFileSync(file, readFileSync(join(examples, "angle_sweep.toml"), "utf8")
    .replace(/^replicates = \d+/m, "replicates = 2")
    .replace(/^"protocol.cycles" = \d+/m, '"protocol.cycles" = 3\n"protocol.hot_mcs" = 20\n"protocol.cold_mcs" = 20\n"foam.bubbles_x" = 8\n"foam.bubbles_y" = 8\n"cavity.area_ratio" = 6')
    .replace(/^"protocol.max_angle_deg" = .*$/m, '"protocol.max_angle_deg" = [9.0, 27.0]'));
  execFileSync(froth, ["sweep", file, "--out", dirs.sweep, "--jobs", "2"], quiet);
  return dirs;
}

const chartPanels = (cat) => cat.figures.filter((f) => f.kind === "chart").reduce((n, f) => n + f.panels.length, 0);

async function getJson(url) {
  const r = await fetch(url);
  if (!r.ok) fail(`GET ${url}: ${r.status}`);
  return { text: await r.clone().text(), json: await r.json() };
}

/** Opens run `entry` and checks its panels are the catalogue's, none saying "no data". */
async function checkRun(page, url, entry, shot) {
  const { json: cat } = await getJson(`${url}/api/run/${entry.index}/figures`);
  const want = chartPanels(cat);
  await page.click(`#runs tr[data-index="${entry.index}"]`);
  await page.waitForFunction((i) => window.frothView.run && window.frothView.run.index === i && window.frothView.catalogue && !window.frothView.loading, entry.index, { timeout: 15000 });
  await page.waitForFunction((n) => document.querySelectorAll("#figures canvas.panel").length === n, want, { timeout: 10000 })
    .catch(async () => fail(`${entry.name} (${entry.kind}): ${await page.evaluate(() => document.querySelectorAll("#figures canvas.panel").length)} panels drawn, the API lists ${want}`));
  if (want === 0) fail(`${entry.name} (${entry.kind}): the catalogue lists no chart panel`);
  const got = await page.evaluate(() => ({
    messages: [...document.querySelectorAll("#figures canvas.panel")].map((c) => [c.dataset.panel, c.dataset.message]),
    titles: [...document.querySelectorAll("#figures .figure h3")].map((h) => h.textContent),
    notes: [...document.querySelectorAll("#figures ul.notes li")].map((li) => li.textContent),
    colours: [...document.getElementById("colour").options].map((o) => o.value),
    text: document.body.innerText,
  }));
  const titles = cat.figures.map((f) => f.title);
  if (JSON.stringify(got.titles) !== JSON.stringify(titles)) fail(`${entry.name}: figure titles ${JSON.stringify(got.titles)}, the API's ${JSON.stringify(titles)}`);
  if (JSON.stringify(got.notes) !== JSON.stringify(cat.notes)) fail(`${entry.name}: notes ${JSON.stringify(got.notes)}, the API's ${JSON.stringify(cat.notes)}`);
  const colourings = cat.colourings.map((c) => c.key);
  if (JSON.stringify(got.colours) !== JSON.stringify(colourings)) fail(`${entry.name}: colour options ${got.colours}, the API's ${colourings}`);
  const empties = cat.figures.flatMap((f) => (f.panels || []).filter((p) => p.empty).map((p) => [p.title, p.empty]));
  for (const [panel, message] of got.messages) {
    if (/no data|waiting for/i.test(message)) fail(`${entry.name} is complete, yet its panel "${panel}" says "${message}"`);
    if (message && !empties.some(([t, e]) => t === panel && e === message) && !/no points|log axis/.test(message)) fail(`${entry.name}: panel "${panel}" says "${message}"`);
  }
  if (/no data/i.test(got.text)) fail(`${entry.name}: the page says "no data"`);
  step(`${entry.name} (${entry.kind}): ${want} panels in ${titles.length} figures (${titles.join(", ")}), ${empties.length} empty by the catalogue, notes ${JSON.stringify(cat.notes)}`);
  // Clicking a panel against MCS seeks the player (near its right end: a late snapshot); a panel
  // against anything else leaves it where it is.
  const seekable = cat.figures.flatMap((f) => f.panels || []).filter((p) => p.x_is_mcs && !p.empty && !p.log_x);
  const other = cat.figures.flatMap((f) => f.panels || []).find((p) => !p.x_is_mcs && !p.empty);
  if (seekable.length && (await page.evaluate(() => window.frothView.snapshots.length)) > 2) {
    const box = await page.locator(`#figures canvas.panel[data-panel="${seekable[0].title}"]`).first().boundingBox();
    await page.mouse.click(box.x + box.width - 16, box.y + box.height / 2);
    await page.waitForFunction(() => window.frothView.index >= window.frothView.snapshots.length - 2, null, { timeout: 5000 })
      .catch(() => fail(`${entry.name}: a click near the right end of "${seekable[0].title}" did not seek to a late snapshot`));
    if (other) {
      const before = await page.evaluate(() => window.frothView.index);
      const b2 = await page.locator(`#figures canvas.panel[data-panel="${other.title}"]`).first().boundingBox();
      await page.mouse.click(b2.x + 70, b2.y + b2.height / 2);
      await page.waitForTimeout(200);
      if ((await page.evaluate(() => window.frothView.index)) !== before) fail(`${entry.name}: a click on "${other.title}" (not against MCS) moved the player`);
    }
    await page.locator("#first").click();
  }
  // A pictures figure switches the player's colouring.
  const pictures = cat.figures.find((f) => f.kind === "pictures" && colourings.includes(f.colouring));
  if (pictures) {
    await page.click(`#figures button.colouring[data-colouring="${pictures.colouring}"]`);
    const now = await page.evaluate(() => [document.getElementById("colour").value, window.frothView.colour]);
    if (now[0] !== pictures.colouring || now[1] !== pictures.colouring) fail(`the ${pictures.title} figure's button left the colouring at ${now}`);
  }
  await page.evaluate(() => window.scrollTo(0, 0)); // the click scrolled; the player is sticky
  await page.screenshot({ path: join(shots, shot), fullPage: true });
  return cat;
}

async function catalogueView(browser) {
  const dirs = catalogueRuns();
  const served = await serve([dirs.study, dirs.coarsening, dirs.shear, dirs.sweep]);
  const url = served.url.replace(/\/$/, ""), child = served.child;
  step(`froth view (4 kinds) serves ${url}`);
  const { json: runs } = await getJson(`${url}/api/runs`);
  const byDir = (d) => runs.find((r) => resolve(r.name) === resolve(d) || r.name.endsWith(d.split("/").pop())) || fail(`no run ${d} in /api/runs`);
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on("pageerror", (e) => fail(`the page threw: ${e.message}`));

  // Numbers as written: the parser keeps integers beyond 2^53 exact, on both of its paths.
  const parsed = await (async () => {
    await open(page, url);
    await page.waitForFunction(() => window.frothJson && window.frothView.runs.length, null, { timeout: 15000 });
    return page.evaluate(() => {
      const text = '{"s":"a\\"b 12345678901234567890\\\\","seed":442511062514212596,"n":-9007199254740993,"ok":9007199254740991,"f":1.5e300,"g":-0.25,"l":[18446744073709551615]}';
      return [true, false].map((scanner) => window.frothJson.parseJson(text, scanner));
    });
  })();
  for (const p of parsed) {
    const want = { s: 'a"b 12345678901234567890\\', seed: BIG_SEED, n: "-9007199254740993", ok: 9007199254740991, f: 1.5e300, g: -0.25, l: ["18446744073709551615"] };
    if (JSON.stringify(p) !== JSON.stringify(want)) fail(`parseJson gave ${JSON.stringify(p)}, want ${JSON.stringify(want)}`);
  }

  // The run list: a table per (sweep, kind), the entries' columns as headers.
  const groups = [...new Set(runs.map((r) => `${r.group ?? ""}|${r.kind}`))];
  const tables = await page.evaluate(() => [...document.querySelectorAll("#runs .run-group")].map((g) => ({
    key: g.dataset.group, heading: g.querySelector("h3").textContent, headers: [...g.querySelectorAll("th")].map((th) => th.textContent), rows: g.querySelectorAll("tbody tr").length })));
  if (JSON.stringify(tables.map((t) => t.key)) !== JSON.stringify(groups)) fail(`run tables ${JSON.stringify(tables.map((t) => t.key))}, the runs' (group, kind)s ${JSON.stringify(groups)}`);
  for (const t of tables) {
    const members = runs.filter((r) => `${r.group ?? ""}|${r.kind}` === t.key);
    const want = ["run", ...members[0].columns.map((c) => c.label), "done"];
    if (JSON.stringify(t.headers) !== JSON.stringify(want) || t.rows !== members.length) fail(`table ${t.heading}: headers ${JSON.stringify(t.headers)} × ${t.rows} rows, want ${JSON.stringify(want)} × ${members.length}`);
  }
  step(`run list: ${tables.map((t) => t.heading).join("; ")}`);
  const kinds = new Set([dirs.study, dirs.coarsening, dirs.shear].map((d) => byDir(d).kind));
  if (kinds.size !== 3) fail(`the study, coarsening and steady-shear runs have kinds ${[...kinds]}`);

  // Sorting the sweep's table by a column: by value, then reversed; the selected run stays marked.
  const sweepTable = tables.findIndex((t) => !t.key.startsWith("|"));
  if (sweepTable < 0) fail("no table for the sweep's runs");
  const members = runs.filter((r) => `${r.group ?? ""}|${r.kind}` === tables[sweepTable].key);
  const column = members[0].columns.findIndex((_, c) => new Set(members.map((r) => JSON.stringify(r.columns[c].value))).size > 1);
  if (column < 0) fail("no column of the sweep's runs has values that differ");
  const order = async () => page.evaluate((i) => [...document.querySelectorAll("#runs .run-group")[i].querySelectorAll("tbody tr")].map((tr) => Number(tr.dataset.index)), sweepTable);
  // Numbers numerically, then strings lexically, null last whichever the direction.
  const rank = (v) => (v == null ? 2 : typeof v === "number" ? 0 : 1);
  const inOrder = (a, b, dir) => (rank(a) !== rank(b) ? (rank(a) === 2 ? false : rank(b) === 2 ? true : (rank(a) - rank(b)) * dir < 0)
    : rank(a) === 2 || (rank(a) === 0 ? (b - a) * dir >= 0 : a === b || (a < b) === dir > 0));
  for (const dir of [1, -1]) {
    await page.locator("#runs .run-group").nth(sweepTable).locator("th").nth(column + 1).click();
    const vs = (await order()).map((i) => runs[i].columns[column].value);
    if (!vs.every((v, i) => i === 0 || inOrder(vs[i - 1], v, dir))) fail(`sorted by ${members[0].columns[column].label} (${dir > 0 ? "up" : "down"}), the sweep's table reads ${JSON.stringify(vs)}`);
  }
  const selected = await page.evaluate(() => [...document.querySelectorAll("#runs tr.selected")].map((tr) => Number(tr.dataset.index)));
  const current = await page.evaluate(() => window.frothView.run.index);
  if (JSON.stringify(selected) !== JSON.stringify([current])) fail(`after sorting, rows ${selected} are marked selected; the run shown is ${current}`);
  step(`sweep table sorted by ${members[0].columns[column].label} both ways`);

  // Every kind's panels are the catalogue's; the big seed shows as written.
  await checkRun(page, url, byDir(dirs.study), "study.png");
  const coarse = byDir(dirs.coarsening);
  await checkRun(page, url, coarse, "coarsening.png");
  const fileText = readFileSync(join(dirs.coarsening, "summary.json"), "utf8");
  const digits = /"seed":\s*(\d+)/.exec(fileText)[1];
  if (digits !== BIG_SEED) fail(`summary.json's seed is ${digits}, the run was given ${BIG_SEED}`);
  await page.waitForFunction(() => document.getElementById("summary-seed"), null, { timeout: 10000 });
  const shown = await page.evaluate(() => ({ seed: document.getElementById("summary-seed").textContent, raw: document.getElementById("summary-raw").textContent, entry: String(window.frothView.run.seed) }));
  if (shown.seed !== digits) fail(`the summary shows seed ${shown.seed}; summary.json has ${digits}`);
  if (shown.raw !== fileText) fail("the raw summary.json view is not the file's text");
  if (!shown.raw.includes(`"seed": ${BIG_SEED}`)) fail(`the raw summary.json view lacks "seed": ${BIG_SEED}`);
  if (shown.entry !== BIG_SEED) fail(`the run's /api/runs entry has seed ${shown.entry} on the page`);
  step(`seed ${BIG_SEED}: summary panel, raw summary.json and the run entry show it exactly`);
  await checkRun(page, url, byDir(dirs.shear), "steady_shear.png");

  // The sweep view: its plot of <q>_mean ± se against the grid key, and the sweep's own figures.
  const { json: sweeps } = await getJson(`${url}/api/sweeps`);
  if (sweeps.length !== 1) fail(`/api/sweeps lists ${sweeps.length} sweeps, want 1`);
  const sw = sweeps[0];
  await checkRun(page, url, runs[sw.runs[0]], "sweep.png");
  // The sweep's own figures are folded away until asked for.
  await page.click("#sweep-figures-box > summary");
  await page.waitForFunction((n) => document.querySelectorAll("#sweep-figures canvas.panel").length === n, chartPanels(sw.figures), { timeout: 10000 })
    .catch(() => {});
  const sweepView = await page.evaluate(() => ({
    hidden: document.getElementById("sweeps-panel").hidden,
    keys: [...document.getElementById("sweep-x").options].map((o) => o.value),
    quantities: [...document.getElementById("sweep-q").options].map((o) => o.value),
    series: Number(document.getElementById("sweep-plot").dataset.series), message: document.getElementById("sweep-plot").dataset.message,
    panels: document.querySelectorAll("#sweep-figures canvas.panel").length,
  }));
  if (sweepView.hidden) fail("the sweep view is hidden though /api/sweeps lists a sweep");
  if (JSON.stringify(sweepView.keys) !== JSON.stringify(sw.keys) || JSON.stringify(sweepView.quantities) !== JSON.stringify(sw.quantities)) fail(`sweep selects ${JSON.stringify(sweepView)}; the API's keys ${sw.keys}, quantities ${sw.quantities}`);
  const combos = new Set(sw.rows.map((r) => sw.keys.slice(1).map((k) => r[k]).join("|"))).size;
  if (sweepView.series !== combos || sweepView.message) fail(`the sweep plot has ${sweepView.series} series (want ${combos}), message "${sweepView.message}"`);
  if (sweepView.panels !== chartPanels(sw.figures)) fail(`the sweep's figures: ${sweepView.panels} panels drawn, the API lists ${chartPanels(sw.figures)}`);
  // The other key on x: a series per value of the first.
  await page.selectOption("#sweep-x", sw.keys[sw.keys.length - 1]);
  const series2 = await page.evaluate(() => Number(document.getElementById("sweep-plot").dataset.series));
  const combos2 = new Set(sw.rows.map((r) => sw.keys.slice(0, -1).map((k) => r[k]).join("|"))).size;
  if (series2 !== combos2) fail(`with ${sw.keys[sw.keys.length - 1]} on x the sweep plot has ${series2} series, want ${combos2}`);
  step(`sweep ${sw.name}: keys ${sw.keys}, ${sw.quantities.length} quantities, ${sweepView.series} series, ${sweepView.panels} figure panels`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(shots, "sweep.png"), fullPage: true });
  await page.close();
  stop(child);
}

async function liveRun(browser) {
  // With FROTH_BROWSER_RUN (screenshots for the docs), the built-in config; else a small foam.
  const small = ["--set", "foam.bubbles_x=12", "--set", "foam.bubbles_y=12", "--set", "cavity.area_ratio=6",
    "--set", "protocol.cycles=200", "--set", "protocol.hot_mcs=50", "--set", "protocol.cold_mcs=50"];
  const { url, child } = await serve(["--live", "--seed", "2", "--every", "5", "--measure-every", "50",
    "--save-dir", join(tmp, "saved"), ...(process.env.FROTH_BROWSER_RUN ? [] : small)]);
  step(`froth view --live serves ${url}`);
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on("pageerror", (e) => fail(`the page threw: ${e.message}`));
  await open(page, url);
  await page.waitForFunction(() => window.frothLive && window.frothLive.framesDrawn >= 3 && window.frothLive.state, null, { timeout: 15000 });
  const mcs0 = Number(await page.textContent("#mcs"));
  await page.waitForFunction((m) => Number(document.getElementById("mcs").textContent) > m + 50, mcs0, { timeout: 10000 });
  const colours = await canvasColours(page);
  if (colours.cavityPixels < 100 || colours.bubbleColours < 50) fail(`live canvas: ${colours.cavityPixels} cavity pixels, ${colours.bubbleColours} bubble colours`);

  // A temperature the engine cannot take is refused with a message.
  await page.fill("#temp", "-1");
  await page.click("#apply-temp");
  await page.waitForFunction(() => /temperature: must be a finite number ≥ 0, got -1/.test(document.getElementById("live-msg").textContent), null, { timeout: 5000 });

  const T = 1.75;
  await page.fill("#temp", String(T));
  await page.click("#apply-temp");
  await page.waitForFunction((T) => window.frothLive.state && window.frothLive.state.temperature === T && window.frothLive.state.mode === "manual", T, { timeout: 10000 });
  // A protocol that ran to its end waits for Resume.
  if (await page.evaluate(() => window.frothLive.state.paused)) await page.click("#live-resume");
  // The rows measured since run at T: the live timeseries shows it.
  await page.waitForFunction((T) => window.frothLive.rows.filter((r) => r.temperature === T).length >= 3, T, { timeout: 15000 });
  const mcs1 = Number(await page.textContent("#mcs"));
  await page.waitForTimeout(1000);
  const mcs2 = Number(await page.textContent("#mcs"));
  if (!(mcs2 > mcs1)) fail(`MCS shown did not advance after the temperature change (${mcs1} → ${mcs2})`);
  const stats = await page.evaluate(() => ({ fps: window.frothLive.fps, rate: window.frothLive.state.mcs_per_second, rows: window.frothLive.rows.length, dropped: window.frothLive.dropped }));
  step(`live: MCS ${mcs1} → ${mcs2} in 1 s; ${stats.rate.toFixed(0)} MCS/s, ${stats.fps.toFixed(1)} frames/s drawn, ${stats.dropped} dropped, ${stats.rows} rows`);
  // Its plots are the live catalogue's.
  const { json: cat } = await getJson(`${url.replace(/\/$/, "")}/api/live/figures`);
  const want = chartPanels(cat);
  if (want === 0) fail("/api/live/figures lists no chart panel after rows were measured");
  await page.waitForFunction((n) => document.querySelectorAll("#figures canvas.panel").length === n && [...document.querySelectorAll("#figures canvas.panel")].some((c) => !c.dataset.message), want, { timeout: 10000 })
    .catch(async () => fail(`live: ${await page.evaluate(() => document.querySelectorAll("#figures canvas.panel").length)} panels drawn, /api/live/figures lists ${want}`));
  step(`live: ${want} panels from /api/live/figures`);
  await page.screenshot({ path: join(shots, "view-live.png") });
  await page.close();
  stop(child);
}

// ---------------------------------------------------------------- a 3D run (issue 25)

async function solidRun(browser) {
  const runDir = join(tmp, "run3d");
  const config = join(tmp, "run3d.toml");
  writeFileSync(config, [
    "[model]", 'boundary_y = "walls"', "lambda_bubble = 0.0", "neighbor_order = 3",
    "[foam]", 'init = "voronoi"', "width = 40", "height = 32", "depth = 24", "bubbles = 120", "relax_mcs = 0",
    "[cavity]", "area_ratio = 0.0",
    "[protocol]", 'kind = "coarsening"', "temperature = 0.0", "mcs = 20", "measurements = 2", 'spacing = "even"', "",
  ].join("\n"));
  step("making a small 3D run");
  execFileSync(froth, ["run", "--seed", "2", "--out", runDir, config], { stdio: "inherit" });
  const { url, child } = await serve([runDir]);
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on("pageerror", (e) => fail(`the page threw: ${e.message}`));
  await open(page, url);
  await page.waitForFunction(() => window.frothView && window.frothView.frame && !window.frothView.loading, null, { timeout: 15000 });
  if (await page.isHidden("#depth-controls")) fail("a 3D run's slice controls are hidden");
  // The xy slice in the middle of the depth: 40 × 32 sites.
  const first = await page.evaluate(() => ({ w: window.frothView.frame.width, h: window.frothView.frame.height, at: window.frothView.depthAt, labels: Array.from(window.frothView.frame.labels) }));
  if (first.w !== 40 || first.h !== 32 || first.at !== 12) fail(`the first slice is ${first.w}×${first.h} at z = ${first.at}; want 40×32 at z = 12`);
  // The slice is the lattice's: label at (x, y) is the npy's [12, y, x].
  const ok = await page.evaluate(async () => {
    const v = window.frothView;
    const solid = v.solid;
    const f = v.frame;
    for (let y = 0; y < 32; y++) for (let x = 0; x < 40; x++) {
      if (f.labels[y * 40 + x] !== solid.labels[(12 * 32 + y) * 40 + x]) return false;
    }
    return true;
  });
  if (!ok) fail("the xy slice differs from the lattice at z = 12");
  await page.screenshot({ path: join(shots, "view-3d-xy.png") });
  // The depth slider moves the slice; the plane choice turns it.
  await page.fill("#depth", "3");
  await page.dispatchEvent("#depth", "input");
  await page.waitForFunction(() => window.frothView.depthAt === 3);
  const pos = (await page.textContent("#depth-pos")).trim();
  if (pos !== "z = 3 / 23") fail(`the depth readout says "${pos}", want "z = 3 / 23"`);
  await page.selectOption("#plane", "yz");
  await page.waitForFunction(() => window.frothView.frame.width === 32 && window.frothView.frame.height === 24);
  if ((await page.evaluate(() => window.frothView.depthAt)) !== 20) fail("the yz slice does not start at x = W/2 = 20");
  const colours = await canvasColours(page);
  if (colours.bubbleColours < 10) fail(`the yz slice shows only ${colours.bubbleColours} bubble colours`);
  await page.screenshot({ path: join(shots, "view-3d-yz.png") });
  step(`3D run: xy slice 40×32 at z = 12, depth slider to z = 3, yz slice 32×24 at x = 20, ${colours.bubbleColours} bubble colours`);
  await page.close();
  stop(child);
}

let code = 0;
let browser;
try {
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-proxy-server"],
  });
  await finishedRun(browser);
  await typedRun(browser);
  await flowRun(browser);
  await solidRun(browser);
  await catalogueView(browser);
  await liveRun(browser);
  step(`passed; screenshots in ${shots}`);
} catch (e) {
  console.error(`browser test FAILED: ${e.message}`);
  code = 1;
} finally {
  if (browser) await browser.close().catch(() => {});
  children.forEach(stop);
  rmSync(tmp, { recursive: true, force: true });
}
process.exit(code);
