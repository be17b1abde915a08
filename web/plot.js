// Hand-drawn line plots on a canvas: light grid, labelled axes, a legend, a cursor.
// Series colours come from the Okabe–Ito palette, which stays distinct to colour-blind eyes.

export const OKABE_ITO = {
  orange: "#E69F00", sky: "#56B4E9", green: "#009E73", yellow: "#F0E442",
  blue: "#0072B2", vermillion: "#D55E00", purple: "#CC79A7", black: "#000000",
};

/** About `n` round tick values covering [lo, hi]. */
function ticks(lo, hi, n = 5) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / n;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function fmt(v) {
  const a = Math.abs(v);
  if (a === 0) return "0";
  if (a >= 1e5 || a < 1e-3) return v.toExponential(1);
  if (a >= 100) return v.toFixed(0);
  return String(+v.toPrecision(3));
}

/**
 * Draws a plot. spec: {title, xLabel, yLabel, series: [{x, y, colour, label, dash, width, points, step}],
 * cursor: x value or null, band: [x0, x1] shaded, xMin, xMax}.
 * Returns the x scale's inverse (pixel → x) for clicks.
 */
export function linePlot(canvas, spec) {
  const dpr = window.devicePixelRatio || 1;
  const cssW = canvas.clientWidth || 400, cssH = canvas.clientHeight || 150;
  if (canvas.width !== Math.round(cssW * dpr) || canvas.height !== Math.round(cssH * dpr)) {
    canvas.width = Math.round(cssW * dpr);
    canvas.height = Math.round(cssH * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, cssW, cssH);
  const m = { left: 58, right: 12, top: 22, bottom: 32 };
  const W = cssW - m.left - m.right, H = cssH - m.top - m.bottom;
  let xs = [], ys = [];
  for (const s of spec.series) {
    for (let i = 0; i < s.x.length; i++) {
      if (Number.isFinite(s.x[i]) && Number.isFinite(s.y[i])) { xs.push(s.x[i]); ys.push(s.y[i]); }
    }
  }
  const font = "12px system-ui, sans-serif";
  ctx.font = "600 12px system-ui, sans-serif";
  ctx.fillStyle = "#222";
  ctx.textBaseline = "alphabetic";
  ctx.textAlign = "left";
  ctx.fillText(spec.title, 8, 14);
  ctx.font = font;
  if (xs.length === 0) {
    ctx.fillStyle = "#777";
    ctx.fillText("no data yet", m.left + 8, m.top + H / 2);
    return () => null;
  }
  let x0 = spec.xMin ?? Math.min(...xs), x1 = spec.xMax ?? Math.max(...xs);
  let y0 = Math.min(...ys), y1 = Math.max(...ys);
  if (x1 === x0) { x0 -= 1; x1 += 1; }
  if (y1 === y0) { const d = Math.abs(y0) * 0.05 || 1; y0 -= d; y1 += d; }
  const pad = (y1 - y0) * 0.06; y0 -= pad; y1 += pad;
  const X = (x) => m.left + ((x - x0) / (x1 - x0)) * W;
  const Y = (y) => m.top + (1 - (y - y0) / (y1 - y0)) * H;
  // Grid and ticks.
  ctx.strokeStyle = "#e6e6e6"; ctx.lineWidth = 1; ctx.fillStyle = "#555";
  ctx.textAlign = "right"; ctx.textBaseline = "middle";
  for (const t of ticks(y0, y1, Math.max(3, Math.floor(H / 24)))) {
    const py = Math.round(Y(t)) + 0.5;
    ctx.beginPath(); ctx.moveTo(m.left, py); ctx.lineTo(m.left + W, py); ctx.stroke();
    ctx.fillText(fmt(t), m.left - 5, py);
  }
  ctx.textAlign = "center"; ctx.textBaseline = "top";
  for (const t of ticks(x0, x1, Math.max(2, Math.floor(W / 80)))) {
    const px = Math.round(X(t)) + 0.5;
    ctx.beginPath(); ctx.moveTo(px, m.top); ctx.lineTo(px, m.top + H); ctx.stroke();
    ctx.fillText(fmt(t), px, m.top + H + 4);
  }
  ctx.strokeStyle = "#999";
  ctx.strokeRect(m.left + 0.5, m.top + 0.5, W, H);
  ctx.fillStyle = "#333";
  if (spec.xLabel) { ctx.textAlign = "right"; ctx.fillText(spec.xLabel, m.left + W, m.top + H + 17); }
  if (spec.yLabel) {
    ctx.save(); ctx.translate(12, m.top + H / 2); ctx.rotate(-Math.PI / 2);
    ctx.textAlign = "center"; ctx.textBaseline = "middle"; ctx.fillText(spec.yLabel, 0, 0); ctx.restore();
  }
  if (spec.band) {
    ctx.fillStyle = "rgba(213, 94, 0, 0.07)";
    const a = X(Math.max(x0, spec.band[0])), b = X(Math.min(x1, spec.band[1]));
    ctx.fillRect(a, m.top, b - a, H);
  }
  ctx.save();
  ctx.beginPath(); ctx.rect(m.left, m.top, W, H); ctx.clip();
  for (const s of spec.series) {
    ctx.strokeStyle = s.colour; ctx.fillStyle = s.colour;
    ctx.lineWidth = s.width ?? 1.5;
    ctx.setLineDash(s.dash ?? []);
    if (s.points) {
      for (let i = 0; i < s.x.length; i++) {
        if (!Number.isFinite(s.y[i])) continue;
        ctx.beginPath(); ctx.arc(X(s.x[i]), Y(s.y[i]), 1.8, 0, 2 * Math.PI); ctx.fill();
      }
    } else {
      ctx.beginPath();
      let pen = false;
      for (let i = 0; i < s.x.length; i++) {
        if (!Number.isFinite(s.y[i])) { pen = false; continue; }
        // A step series holds each value until the next point (a setting, not a measurement).
        if (pen && s.step) ctx.lineTo(X(s.x[i]), Y(s.y[i - 1]));
        if (pen) ctx.lineTo(X(s.x[i]), Y(s.y[i])); else ctx.moveTo(X(s.x[i]), Y(s.y[i]));
        pen = true;
      }
      ctx.stroke();
    }
  }
  ctx.setLineDash([]);
  if (spec.cursor != null && Number.isFinite(spec.cursor)) {
    const px = Math.round(X(spec.cursor)) + 0.5;
    ctx.strokeStyle = "#333"; ctx.lineWidth = 1; ctx.setLineDash([3, 3]);
    ctx.beginPath(); ctx.moveTo(px, m.top); ctx.lineTo(px, m.top + H); ctx.stroke();
    ctx.setLineDash([]);
  }
  ctx.restore();
  // Legend, top right, for plots with more than one series.
  const named = spec.series.filter((s) => s.label);
  if (named.length > 1) {
    ctx.font = font; ctx.textAlign = "left"; ctx.textBaseline = "middle";
    let lx = m.left + W - 8;
    const widths = named.map((s) => ctx.measureText(s.label).width + 30);
    lx -= widths.reduce((a, b) => a + b, 0);
    ctx.fillStyle = "rgba(255,255,255,0.85)";
    ctx.fillRect(lx - 4, m.top + 3, widths.reduce((a, b) => a + b, 0) + 4, 18);
    named.forEach((s, i) => {
      ctx.strokeStyle = s.colour; ctx.fillStyle = s.colour; ctx.lineWidth = 2; ctx.setLineDash(s.dash ?? []);
      if (s.points) { ctx.beginPath(); ctx.arc(lx + 10, m.top + 12, 2.5, 0, 2 * Math.PI); ctx.fill(); }
      else { ctx.beginPath(); ctx.moveTo(lx, m.top + 12); ctx.lineTo(lx + 20, m.top + 12); ctx.stroke(); }
      ctx.setLineDash([]);
      ctx.fillStyle = "#222"; ctx.fillText(s.label, lx + 24, m.top + 12);
      lx += widths[i];
    });
  }
  return (px) => x0 + ((px - m.left) / W) * (x1 - x0);
}
