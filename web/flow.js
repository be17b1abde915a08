// A flow run's fields over the foam (flow.csv: one row per box, averaged over the steady
// state): the mean velocity as arrows from each box centre, as Dollet & Graner draw it, and the
// elastic strain as an ellipse per box. froth plot's flow_fields.png adds the T1 map.

const ARROW = "rgb(20, 20, 20)";
const HALO = "rgba(255, 255, 255, 0.85)";
const ELLIPSE = "rgb(0, 68, 136)"; // Tol's dark blue, on a white halo like the arrows

/** The box spacing of rows (the smallest positive gap between box centres along x, else y). */
function spacing(rows) {
  const gaps = (key) => {
    const v = [...new Set(rows.map((r) => r[key]))].sort((a, b) => a - b);
    let g = Infinity;
    for (let i = 1; i < v.length; i++) g = Math.min(g, v[i] - v[i - 1]);
    return g;
  };
  const g = Math.min(gaps("x"), gaps("y"));
  return Number.isFinite(g) && g > 0 ? g : 8;
}

/**
 * Draws the fields of `rows` over a foam of `height` sites drawn at `scale` pixels per site.
 * Returns the legend's text (the longest arrow's speed), or "" when no row has a velocity.
 */
export function drawFlow(canvas, rows, height, scale) {
  // Boxes the obstacle nearly fills hold a few bubble links, and their averages are noise:
  // those with under a quarter of the median box's links are left out.
  const finite = rows.filter((r) => [r.x, r.y, r.vx, r.vy].every(Number.isFinite));
  const links = finite.map((r) => r.links).filter(Number.isFinite).sort((a, b) => a - b);
  const least = links.length ? 0.25 * links[Math.floor(links.length / 2)] : 0;
  const ok = finite.filter((r) => !Number.isFinite(r.links) || r.links >= least);
  if (!ok.length) return "";
  const ctx = canvas.getContext("2d");
  const box = spacing(ok) * scale;
  const vmax = Math.max(...ok.map((r) => Math.hypot(r.vx, r.vy)));
  const px = (r) => [(r.x + 0.5) * scale, (height - r.y - 0.5) * scale];
  // Ellipses: axes along the strain tensor's eigenvectors, 1 + ε·gain times a circle of a
  // third of a box, gain so that the 90th percentile of |ε| reaches ±50 % (clipped at ±90 %).
  const strains = ok.filter((r) => [r.uxx, r.uxy, r.uyy].every(Number.isFinite));
  const eig = (r) => {
    const m = (r.uxx + r.uyy) / 2, d = Math.hypot((r.uxx - r.uyy) / 2, r.uxy);
    return [m + d, m - d, 0.5 * Math.atan2(2 * r.uxy, r.uxx - r.uyy)];
  };
  const sizes = strains.map((r) => { const [a, b] = eig(r); return Math.max(Math.abs(a), Math.abs(b)); }).sort((a, b) => a - b);
  const emax = Math.max(1e-12, sizes.length ? sizes[Math.floor(0.9 * (sizes.length - 1))] : 0);
  const gain = 0.5 / emax;
  const axis = (e) => (box / 3) * (1 + Math.max(-0.9, Math.min(0.9, gain * e)));
  ctx.save();
  for (const [style, width] of [[HALO, Math.max(2.5, scale * 0.8)], [ELLIPSE, Math.max(1, scale / 3)]]) {
    ctx.strokeStyle = style; ctx.lineWidth = width;
    for (const r of strains) {
      const [a, b, angle] = eig(r);
      const [x, y] = px(r);
      ctx.beginPath();
      // Screen y points down: the angle turns the other way.
      ctx.ellipse(x, y, axis(a), axis(b), -angle, 0, 2 * Math.PI);
      ctx.stroke();
    }
  }
  const arrow = (x, y, dx, dy) => {
    const len = Math.hypot(dx, dy);
    if (len < 0.5) return;
    const ux = dx / len, uy = dy / len, head = Math.min(len * 0.4, box * 0.25);
    ctx.beginPath();
    ctx.moveTo(x, y); ctx.lineTo(x + dx, y + dy);
    ctx.moveTo(x + dx, y + dy); ctx.lineTo(x + dx - head * (ux - 0.5 * uy), y + dy - head * (uy + 0.5 * ux));
    ctx.moveTo(x + dx, y + dy); ctx.lineTo(x + dx - head * (ux + 0.5 * uy), y + dy - head * (uy - 0.5 * ux));
    ctx.stroke();
  };
  for (const [style, width] of [[HALO, Math.max(3, scale)], [ARROW, Math.max(1.5, scale / 2)]]) {
    ctx.strokeStyle = style; ctx.lineWidth = width;
    for (const r of ok) {
      const [x, y] = px(r);
      const k = vmax > 0 ? (0.9 * box) / vmax : 0;
      arrow(x, y, r.vx * k, -r.vy * k);
    }
  }
  ctx.restore();
  return `arrows: mean velocity (longest ${vmax.toPrecision(3)} sites/MCS); blue ellipses: elastic strain (±50 % of a circle at |ε| = ${emax.toPrecision(2)}, the 90th percentile)`;
}
