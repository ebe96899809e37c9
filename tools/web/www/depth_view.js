// Measured against simulated depth at the likelihood's W×H (seed fig. 1.3, as raymcl-view
// draws it): near is red, far is blue, no return / no hit is dark grey.

// Anchors of a rainbow from dark red (near) to dark blue (far), interpolated linearly.
const ANCHORS = [
  [0.00, [122, 4, 3]], [0.12, [206, 39, 5]], [0.25, [250, 110, 22]], [0.38, [244, 194, 54]],
  [0.50, [190, 240, 60]], [0.62, [90, 250, 120]], [0.75, [30, 200, 220]], [0.88, [60, 120, 240]],
  [1.00, [48, 18, 100]],
];
const NONE = [48, 48, 48];

/** Colour of depth d (m) on [dMin, dMax]; out of range or 0 = no return. */
export function depthColor(d, dMin, dMax) {
  if (!(d > 0) || d < dMin || d > dMax) return NONE;
  const t = (d - dMin) / (dMax - dMin);
  for (let k = 1; k < ANCHORS.length; ++k) {
    const [t1, c1] = ANCHORS[k];
    if (t <= t1) {
      const [t0, c0] = ANCHORS[k - 1];
      const u = (t - t0) / (t1 - t0);
      return [0, 1, 2].map((i) => Math.round(c0[i] + u * (c1[i] - c0[i])));
    }
  }
  return ANCHORS[ANCHORS.length - 1][1];
}

function paint(canvas, mm, w, h, dMin, dMax) {
  canvas.width = w;
  canvas.height = h;
  const g = canvas.getContext('2d');
  const img = g.createImageData(w, h);
  for (let i = 0; i < w * h; ++i) {
    const c = mm ? depthColor(mm[i] * 0.001, dMin, dMax) : NONE;
    img.data[4 * i] = c[0];
    img.data[4 * i + 1] = c[1];
    img.data[4 * i + 2] = c[2];
    img.data[4 * i + 3] = 255;
  }
  g.putImageData(img, 0, 0);
}

export class DepthView {
  constructor(measured, simulated, bar) {
    this.measured = measured;
    this.simulated = simulated;
    this.bar = bar;
    this.range = null;
  }

  show(pair) {
    paint(this.measured, pair.measured, pair.w, pair.h, pair.dMin, pair.dMax);
    paint(this.simulated, pair.simulated, pair.w, pair.h, pair.dMin, pair.dMax);
    if (!this.range || this.range[0] !== pair.dMin || this.range[1] !== pair.dMax) {
      this.range = [pair.dMin, pair.dMax];
      this.drawBar(pair.dMin, pair.dMax);
    }
  }

  drawBar(dMin, dMax) {
    const c = this.bar;
    const h = Math.max(60, this.measured.clientHeight || 90);
    c.width = 34;
    c.height = h;
    c.style.height = `${h}px`;
    const g = c.getContext('2d');
    g.clearRect(0, 0, c.width, c.height);
    for (let y = 0; y < h - 10; ++y) {
      const d = dMin + (y / (h - 11)) * (dMax - dMin);
      const col = depthColor(d, dMin, dMax);
      g.fillStyle = `rgb(${col[0]},${col[1]},${col[2]})`;
      g.fillRect(0, y, 8, 1);
    }
    g.fillStyle = '#333';
    g.font = '9px sans-serif';
    g.fillText(`${dMin}m`, 10, 8);
    g.fillText(`${dMax}m`, 10, h - 12);
  }
}
