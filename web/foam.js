// Drawing a labelled lattice: one colour per bubble (by id, by number of sides or by area
// relative to its target) or, in a typed run, per cell type (the colours the catalogue sends),
// the cavity (label 0) in a fixed blue no bubble colour comes near, and a dark wall on every
// site edge between two different labels.

export const CAVITY_RGB = [33, 102, 172];
const WALL_RGB = [35, 35, 45];

// Diverging purple–orange (ColorBrewer PuOr): pale at the centre, never near the cavity's blue.
const PUOR = [
  [179, 88, 6], [224, 130, 20], [253, 184, 99], [247, 247, 247],
  [178, 171, 210], [128, 115, 172], [84, 39, 136],
];

/** Sides 3…9+: hexagons pale, fewer sides orange, more purple. */
export const SIDES_COLOURS = { 3: PUOR[0], 4: PUOR[1], 5: PUOR[2], 6: PUOR[3], 7: PUOR[4], 8: PUOR[5], 9: PUOR[6] };

function hslToRgb(h, s, l) {
  const k = (n) => (n + h / 30) % 12;
  const a = s * Math.min(l, 1 - l);
  const f = (n) => l - a * Math.max(-1, Math.min(k(n) - 3, 9 - k(n), 1));
  return [Math.round(255 * f(0)), Math.round(255 * f(8)), Math.round(255 * f(4))];
}

/** A light, stable colour per bubble id: hues spread by the golden angle, lightness ≥ 0.7. */
export function bubbleRgb(id) {
  let h = Math.imul(id, 0x9e3779b1) >>> 0;
  h ^= h >>> 15;
  const hue = (id * 137.508) % 360;
  const sat = 0.45 + ((h & 0xff) / 255) * 0.25;
  const light = 0.72 + (((h >>> 8) & 0xff) / 255) * 0.1;
  return hslToRgb(hue, sat, light);
}

/** A colour on the diverging scale for `v` in [-1, 1]. */
function diverging(v) {
  const t = (Math.max(-1, Math.min(1, v)) + 1) / 2 * (PUOR.length - 1);
  const i = Math.min(PUOR.length - 2, Math.floor(t));
  const f = t - i;
  return PUOR[i].map((c, k) => Math.round(c + (PUOR[i + 1][k] - c) * f));
}

/** Per-label area and number of sides (distinct first neighbours, walls not counted, the cavity counted). */
export function foamStats(frame, periodicY, withSides = true) {
  const { width: w, height: h, labels } = frame;
  let max = 0;
  for (let i = 0; i < labels.length; i++) if (labels[i] > max) max = labels[i];
  const area = new Float64Array(max + 1);
  const pairs = new Set();
  const n = max + 1;
  for (let y = 0; y < h; y++) {
    const row = y * w;
    const up = y + 1 < h ? (y + 1) * w : periodicY ? 0 : -1;
    for (let x = 0; x < w; x++) {
      const a = labels[row + x];
      area[a] += 1;
      if (!withSides) continue;
      const r = labels[row + ((x + 1) % w)];
      if (r !== a) pairs.add(a < r ? a * n + r : r * n + a);
      if (up >= 0) {
        const u = labels[up + x];
        if (u !== a) pairs.add(a < u ? a * n + u : u * n + a);
      }
    }
  }
  const sides = new Uint16Array(n);
  for (const p of pairs) {
    sides[Math.floor(p / n)] += 1;
    sides[p % n] += 1;
  }
  let bubbles = 0, bubbleArea = 0;
  for (let id = 1; id < n; id++) if (area[id] > 0) { bubbles++; bubbleArea += area[id]; }
  return { area, sides, bubbles, meanArea: bubbles ? bubbleArea / bubbles : 0 };
}

/**
 * The 2-D frame of a 3-D one (`parseNpy`'s {width, height, depth, labels}) in `plane` at `at`
 * along the held axis: "xy" (z = at: x right, y up), "xz" (y = at: x right, z up) or "yz"
 * (x = at: y right, z up), as `froth plot`'s slices_<mcs>.png draws them.
 */
export function sliceOf(frame, plane, at) {
  const { width: w, height: h, depth: d, labels } = frame;
  const ext = [w, h, d];
  const [ar, au, ah] = plane === "xz" ? [0, 2, 1] : plane === "yz" ? [1, 2, 0] : [0, 1, 2];
  const k = Math.max(0, Math.min(ext[ah] - 1, at));
  const nr = ext[ar], nu = ext[au];
  const out = new Uint32Array(nr * nu);
  const c = [0, 0, 0];
  c[ah] = k;
  for (let u = 0; u < nu; u++) {
    c[au] = u;
    for (let r = 0; r < nr; r++) {
      c[ar] = r;
      out[u * nr + r] = labels[(c[2] * h + c[1]) * w + c[0]];
    }
  }
  return { width: nr, height: nu, labels: out, held: ["x", "y", "z"][ah], at: k, extent: ext[ah] };
}

/** "#rrggbb" as [r, g, b]. */
export const hexRgb = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));

/**
 * Draws `frame` into `canvas` at `scale` pixels per site, image top = lattice top row.
 * mode: "bubble" | "sides" | "area" | "type"; target: the area the "area" mode divides by;
 * types: a typed run's catalogue `types` ({names, colours by type index, cells: the type of each cell id}).
 */
export function drawFoam(canvas, frame, { scale = 3, mode = "bubble", walls = true, stats, target = 1, types = null }) {
  const { width: w, height: h, labels } = frame;
  const pw = w * scale, ph = h * scale;
  if (canvas.width !== pw || canvas.height !== ph) { canvas.width = pw; canvas.height = ph; }
  const ctx = canvas.getContext("2d");
  const img = ctx.createImageData(pw, ph);
  const px = img.data;
  const cache = new Map();
  const typeColours = types ? types.colours.map(hexRgb) : null;
  const colour = (id) => {
    let c = cache.get(id);
    if (c) return c;
    if (id === 0) c = CAVITY_RGB;
    else if (mode === "sides") c = SIDES_COLOURS[Math.max(3, Math.min(9, stats.sides[id]))];
    else if (mode === "area") c = diverging((stats.area[id] / target - 1) * 2);
    else if (mode === "type" && typeColours) c = typeColours[types.cells[id]] || WALL_RGB;
    else c = bubbleRgb(id);
    cache.set(id, c);
    return c;
  };
  for (let y = 0; y < h; y++) {
    const row = y * w;
    const top = (h - 1 - y) * scale;
    for (let x = 0; x < w; x++) {
      const id = labels[row + x];
      const base = colour(id);
      const right = labels[row + ((x + 1) % w)] !== id;
      const up = y + 1 < h && labels[row + w + x] !== id;
      for (let j = 0; j < scale; j++) {
        let p = ((top + j) * pw + x * scale) * 4;
        for (let i = 0; i < scale; i++, p += 4) {
          // The wall is the site's right and upper edge (at one pixel a site, the site itself).
          const edge = walls && (scale === 1 ? right || up : (right && i === scale - 1) || (up && j === 0));
          const c = edge ? WALL_RGB : base;
          px[p] = c[0]; px[p + 1] = c[1]; px[p + 2] = c[2]; px[p + 3] = 255;
        }
      }
    }
  }
  ctx.putImageData(img, 0, 0);
}

export const rgbCss = (c) => `rgb(${c[0]},${c[1]},${c[2]})`;

/** Legend entries [(css colour, text)] for a mode (a typed run's `types` names its medium and types). */
export function legend(mode, targetText, types = null) {
  if (mode === "type" && types) return types.names.map((name, k) => [types.colours[k], name]);
  const cavity = [rgbCss(CAVITY_RGB), types ? types.names[0] : "cavity"];
  if (mode === "sides") {
    return [cavity, ...[3, 4, 5, 6, 7, 8, 9].map((s) => [rgbCss(SIDES_COLOURS[s]), s === 9 ? "9+" : String(s)])];
  }
  if (mode === "area") {
    return [cavity, ...[-1, -0.5, 0, 0.5, 1].map((v) => [rgbCss(diverging(v)), (1 + v / 2).toFixed(2)]), ["", targetText]];
  }
  return [cavity, ["", "bubbles: a colour each"]];
}
