// Colours of element values (quality q or energy E, computed by revmesh) and the legend.
//
// Both measures are shown as "badness" on one colormap (three.js's Lut, cool to warm):
// blue is good, red is bad. Quality runs linearly from 1 (regular) to 0 (degenerate);
// energy, which has no upper bound, on a log scale from 0 to four times its threshold.
// Inverted or degenerate elements (q <= 0, E = +inf) get their own colour, black.
import { Color } from 'three';
import { Lut } from 'three/addons/math/Lut.js';

const STEPS = 256;
const lut = new Lut('cooltowarm', STEPS);
const inverted = new Color(0x111111);

export class ColorScale {
  constructor(measure) {
    this.measure = measure; // {name, label, energy, threshold}
    this.top = measure.energy ? 4 * measure.threshold : 1;
  }
  // Badness in [0, 1], or null for an inverted element.
  badness(x) {
    if (Number.isNaN(x)) return null;
    if (this.measure.energy) {
      if (!(x >= 0) || x === Infinity) return null;
      return Math.min(1, Math.log1p(x) / Math.log1p(this.top));
    }
    if (x <= 0) return null;
    return Math.min(1, Math.max(0, 1 - x));
  }
  // Inverse of badness, for the legend's labels.
  valueAt(t) {
    return this.measure.energy ? Math.expm1(t * Math.log1p(this.top)) : 1 - t;
  }
  color(x) {
    const t = this.badness(x);
    return t === null ? inverted : lut.getColor(t);
  }
  isBad(x) {
    if (Number.isNaN(x)) return true;
    return this.measure.energy ? !(x <= this.measure.threshold) : x < this.measure.threshold;
  }
  worstOf(xs) {
    let worst = null;
    for (const x of xs) {
      if (worst === null) worst = x;
      else if (this.measure.energy ? Number.isNaN(x) || x > worst : x < worst || Number.isNaN(x))
        worst = x;
    }
    return worst;
  }
  format(x) {
    if (x === null) return '–';
    if (Number.isNaN(x)) return this.measure.energy ? '+∞ (inverted)' : '≤ 0 (inverted)';
    return x.toPrecision(4);
  }
}

// Draws the legend of `scale` into the element `box`.
export function drawLegend(box, scale) {
  box.replaceChildren();
  const title = document.createElement('div');
  title.className = 'legend-title';
  title.textContent = `world ${scale.measure.label}` + (scale.measure.energy ? ' (log scale)' : '');
  const bar = document.createElement('canvas');
  bar.width = 256;
  bar.height = 14;
  bar.className = 'legend-bar';
  const g = bar.getContext('2d');
  for (let i = 0; i < 256; i++) {
    g.fillStyle = lut.getColor(i / 255).getStyle();
    g.fillRect(i, 0, 1, 14);
  }
  // The threshold: elements on the red side of this mark are "bad" for the remesher.
  const tThreshold = scale.badness(scale.measure.threshold);
  g.fillStyle = '#000';
  g.fillRect(Math.round(tThreshold * 255) - 1, 0, 2, 14);
  const ticks = document.createElement('div');
  ticks.className = 'legend-ticks';
  for (const t of [0, 0.25, 0.5, 0.75, 1]) {
    const s = document.createElement('span');
    s.textContent = Number(scale.valueAt(t).toPrecision(2)).toString();
    ticks.appendChild(s);
  }
  const note = document.createElement('div');
  note.className = 'legend-note';
  const sw = document.createElement('span');
  sw.className = 'swatch';
  sw.style.background = inverted.getStyle();
  note.append(
    `| threshold ${scale.measure.threshold} (${scale.measure.energy ? 'E >' : 'q <'} it is bad)  `,
    sw,
    ' inverted or degenerate',
  );
  box.append(title, bar, ticks, note);
}
