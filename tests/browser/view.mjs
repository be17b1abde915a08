// The browser test of `froth view` (issue 14): Debian's chromium, headless, driven by
// playwright-core. Usage: node view.mjs FROTH_BIN — see run.sh. Screenshots go to
// $FROTH_SCREENSHOTS (default target/browser-screenshots/). Exits non-zero on any failure.

import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, mkdirSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { chromium } from "playwright-core";

const froth = resolve(process.argv[2] || "target/release/froth");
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
  await page.goto(url);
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

async function liveRun(browser) {
  // With FROTH_BROWSER_RUN (screenshots for the docs), the built-in config; else a small foam.
  const small = ["--set", "foam.bubbles_x=12", "--set", "foam.bubbles_y=12", "--set", "cavity.area_ratio=6",
    "--set", "protocol.cycles=200", "--set", "protocol.hot_mcs=50", "--set", "protocol.cold_mcs=50"];
  const { url, child } = await serve(["--live", "--seed", "2", "--every", "5", "--measure-every", "50",
    "--save-dir", join(tmp, "saved"), ...(process.env.FROTH_BROWSER_RUN ? [] : small)]);
  step(`froth view --live serves ${url}`);
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  page.on("pageerror", (e) => fail(`the page threw: ${e.message}`));
  await page.goto(url);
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
  await page.screenshot({ path: join(shots, "view-live.png") });
  await page.close();
  stop(child);
}

let code = 0;
let browser;
try {
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  await finishedRun(browser);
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
