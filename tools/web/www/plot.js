// The time plot: the best particle's log-likelihood per valid pixel, the particle count, and
// the latency (frame received -> estimate published) with the filter step time, over the last
// minute of estimates, one strip each with its own scale.
const STRIPS = [
  { label: 'log-likelihood / pixel', series: [{ index: 1, color: '#145ac8' }], unit: '' },
  { label: 'particles', series: [{ index: 2, color: '#f57814' }], unit: '', zero: true },
  { label: 'latency, step (ms)', series: [{ index: 3, color: '#a93226' }, { index: 4, color: '#2d7d2d' }],
    unit: ' ms', zero: true },
];

function fmt(x) {
  const a = Math.abs(x);
  if (a >= 1000) return x.toFixed(0);
  if (a >= 10) return x.toFixed(1);
  return x.toFixed(2);
}

export class TimePlot {
  constructor(canvas, windowSeconds = 60) {
    this.canvas = canvas;
    this.windowSeconds = windowSeconds;
    this.pending = false;
  }

  requestDraw(samples) {
    this.samples = samples;
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }

  draw() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth, h = c.clientHeight;
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    const samples = this.samples || [];
    g.font = '10px sans-serif';
    if (samples.length === 0) {
      g.fillStyle = '#777';
      g.fillText('no estimates yet', 8, 16);
      return;
    }
    const tEnd = samples[samples.length - 1][0];
    const tStart = tEnd - this.windowSeconds;
    let first = samples.length - 1;
    while (first > 0 && samples[first - 1][0] >= tStart) --first;
    const shown = samples.slice(first);
    const left = 44, right = 8, stripH = (h - 14) / STRIPS.length;
    const xOf = (t) => left + (t - tStart) / this.windowSeconds * (w - left - right);
    STRIPS.forEach((strip, k) => {
      const top = k * stripH + 2, bottom = top + stripH - 12;
      let lo = Infinity, hi = -Infinity;
      for (const s of shown) for (const ser of strip.series) {
        const v = s[ser.index];
        if (v === null || !Number.isFinite(v)) continue;
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
      if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
      if (strip.zero) lo = Math.min(0, lo);
      if (hi - lo < 1e-9) { hi += 0.5; lo -= 0.5; }
      const yOf = (v) => bottom - (v - lo) / (hi - lo) * (bottom - top);
      g.strokeStyle = '#ddd';
      g.lineWidth = 1;
      g.strokeRect(left, top, w - left - right, bottom - top);
      g.fillStyle = '#666';
      g.fillText(fmt(hi), 2, top + 8);
      g.fillText(fmt(lo), 2, bottom);
      for (const ser of strip.series) {
        g.strokeStyle = ser.color;
        g.lineWidth = 1.5;
        g.beginPath();
        let started = false;
        for (const s of shown) {
          const v = s[ser.index];
          if (v === null || !Number.isFinite(v)) { started = false; continue; }
          const x = xOf(s[0]), y = yOf(v);
          if (started) g.lineTo(x, y); else g.moveTo(x, y);
          started = true;
        }
        g.stroke();
      }
      const last = shown[shown.length - 1];
      const now = strip.series.map((ser) => (last[ser.index] === null ? '—' : fmt(last[ser.index]))).join(', ');
      g.fillStyle = '#333';
      g.fillText(`${strip.label}: ${now}${strip.unit}`, left + 4, top + 10);
    });
    g.fillStyle = '#666';
    g.fillText(`-${this.windowSeconds} s`, left, h - 2);
    g.fillText('now', w - right - 18, h - 2);
  }
}
