// The top-down map: the mesh cut at camera height over the free space (as raymcl-view draws
// it), the trajectory, the particle cloud and the estimate with its 2-sigma ellipse and heading
// wedge. Pan by dragging, zoom with the wheel; in pose mode (or with Shift) a drag sets a pose
// like rviz's "2D Pose Estimate": press at the position, release towards the heading.
export const COLORS = {
  outside: '#dedede', free: '#ffffff', wall: '#141414', trajectory: '#5a8cdc',
  cloud: '#f57814', estimate: '#145ac8', wedge: 'rgba(20, 90, 200, 0.18)', pose: '#28a028',
  ink: '#1e1e1e',
};

/** Consecutive trajectory points further apart are not joined (m). */
const MAX_STEP_M = 2.0;

/** 1, 2 or 5 × 10^k close to `target` (scale bar lengths). */
function niceLength(target) {
  const mag = Math.pow(10, Math.floor(Math.log10(Math.max(target, 1e-6))));
  let best = mag;
  for (const m of [1, 2, 5, 10]) if (m * mag <= target * 1.5) best = m * mag;
  return best;
}

export class MapView {
  /** onPose(x, y, yaw) is called when a drag sets a pose. */
  constructor(canvas, onPose) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.onPose = onPose;
    this.scale = 20;       // pixels per metre
    this.ox = 0;           // canvas x of map x = 0
    this.oy = 0;           // canvas y of map y = 0
    this.bounds = null;
    this.segments = null;
    this.freeImage = null;
    this.poseMode = false;
    this.drag = null;      // {kind: 'pan'|'pose', ...}
    this.follow = false;
    this.zoomTo = null;    // a scale to apply, centred on the estimate, once there is one
    this.pending = false;
    this.state = null;
    this.fitted = false;
    this.attach();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
      if (!this.fitted) this.fit();
      this.requestDraw();
    }
  }

  setBounds(b) {
    this.bounds = b;
    if (!this.fitted) this.fit();
  }

  setSegments(segments) {
    this.segments = segments;
    this.requestDraw();
  }

  /** Free cells into an image of one pixel per cell, scaled up when drawn. */
  setFreeSpace(fs) {
    if (!fs || fs.w === 0 || fs.h === 0) { this.freeImage = null; return; }
    const img = new ImageData(fs.w, fs.h);
    for (let j = 0; j < fs.h; ++j) {
      for (let i = 0; i < fs.w; ++i) {
        if (!fs.grid[j * fs.w + i]) continue;
        const p = 4 * ((fs.h - 1 - j) * fs.w + i);  // image rows go down, map y goes up
        img.data[p] = img.data[p + 1] = img.data[p + 2] = 255;
        img.data[p + 3] = 255;
      }
    }
    const c = document.createElement('canvas');
    c.width = fs.w;
    c.height = fs.h;
    c.getContext('2d').putImageData(img, 0, 0);
    this.freeImage = { canvas: c, x0: fs.x0 - fs.cell / 2, y1: fs.y0 + (fs.h - 0.5) * fs.cell,
                       w: fs.w * fs.cell, h: fs.h * fs.cell };
    this.requestDraw();
  }

  cssSize() { return [this.canvas.clientWidth, this.canvas.clientHeight]; }

  /** Shows the whole map below the toolbar (`topInset` CSS pixels hidden at the top). */
  fit() {
    const [w, h] = this.cssSize();
    const top = this.topInset ? this.topInset() : 0;
    if (!this.bounds || w < 2 || h - top < 2) return;
    const b = this.bounds;
    const pad = 0.03 * Math.max(b.x_max - b.x_min, b.y_max - b.y_min, 1);
    const ww = b.x_max - b.x_min + 2 * pad, wh = b.y_max - b.y_min + 2 * pad;
    this.scale = Math.min(w / ww, (h - top) / wh);
    this.ox = w / 2 - this.scale * (b.x_min + b.x_max) / 2;
    this.oy = top + (h - top) / 2 + this.scale * (b.y_min + b.y_max) / 2;
    this.fitted = true;
    this.requestDraw();
  }

  /** Map (x, y) to canvas CSS pixels. */
  mapToCanvas(x, y) { return [this.ox + x * this.scale, this.oy - y * this.scale]; }
  canvasToMap(cx, cy) { return [(cx - this.ox) / this.scale, (this.oy - cy) / this.scale]; }
  /** Map (x, y) to page (client) coordinates: where a mouse event at that point lands. */
  mapToPage(x, y) {
    const r = this.canvas.getBoundingClientRect();
    const [cx, cy] = this.mapToCanvas(x, y);
    return [r.left + cx, r.top + cy];
  }

  centreOn(x, y) {
    const [w, h] = this.cssSize();
    this.ox = w / 2 - x * this.scale;
    this.oy = h / 2 + y * this.scale;
    this.requestDraw();
  }

  setPoseMode(on) {
    this.poseMode = on;
    this.canvas.classList.toggle('posing', on);
  }

  attach() {
    const c = this.canvas;
    const local = (e) => { const r = c.getBoundingClientRect(); return [e.clientX - r.left, e.clientY - r.top]; };
    c.addEventListener('mousedown', (e) => {
      if (e.button !== 0) return;
      e.preventDefault();
      const [cx, cy] = local(e);
      if (this.poseMode || e.shiftKey) {
        const [x, y] = this.canvasToMap(cx, cy);
        this.drag = { kind: 'pose', x, y, cx, cy, ex: cx, ey: cy };
      } else {
        this.drag = { kind: 'pan', cx, cy, ox: this.ox, oy: this.oy };
      }
    });
    window.addEventListener('mousemove', (e) => {
      if (!this.drag) return;
      const [cx, cy] = local(e);
      if (this.drag.kind === 'pan') {
        this.ox = this.drag.ox + cx - this.drag.cx;
        this.oy = this.drag.oy + cy - this.drag.cy;
      } else {
        this.drag.ex = cx;
        this.drag.ey = cy;
      }
      this.requestDraw();
    });
    window.addEventListener('mouseup', (e) => {
      if (!this.drag) return;
      const d = this.drag;
      this.drag = null;
      if (d.kind === 'pose') {
        const [cx, cy] = local(e);
        // Heading towards the release point; a click without a drag keeps heading 0 (map +X).
        const dx = cx - d.cx, dy = d.cy - cy;
        const yaw = Math.hypot(dx, dy) >= 4 ? Math.atan2(dy, dx) : 0;
        this.setPoseMode(false);
        this.onPose(d.x, d.y, yaw);
      }
      this.requestDraw();
    });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const [cx, cy] = local(e);
      const f = Math.exp(-e.deltaY * 0.0015);
      const s = Math.min(2000, Math.max(0.5, this.scale * f));
      const [x, y] = this.canvasToMap(cx, cy);
      this.scale = s;
      this.ox = cx - x * s;
      this.oy = cy + y * s;
      this.requestDraw();
    }, { passive: false });
  }

  /** Draws at the next animation frame (once, however many updates came before it). */
  requestDraw() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }

  draw() {
    const st = this.state;
    const dpr = window.devicePixelRatio || 1;
    const g = this.ctx;
    const [w, h] = this.cssSize();
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = COLORS.outside;
    g.fillRect(0, 0, w, h);
    if (this.zoomTo && st && st.estimate) {
      this.scale = this.zoomTo;
      this.zoomTo = null;
      this.centreOn(st.estimate.x, st.estimate.y);
    }
    if (this.follow && st && st.estimate) {
      const [ex, ey] = this.mapToCanvas(st.estimate.x, st.estimate.y);
      if (ex < w * 0.25 || ex > w * 0.75 || ey < h * 0.25 || ey > h * 0.75) {
        this.ox += w / 2 - ex;
        this.oy += h / 2 - ey;
      }
    }
    if (this.freeImage) {
      const f = this.freeImage;
      const [px, py] = this.mapToCanvas(f.x0, f.y1);
      g.imageSmoothingEnabled = false;
      g.drawImage(f.canvas, px, py, f.w * this.scale, f.h * this.scale);
    }
    if (this.segments) {
      g.strokeStyle = COLORS.wall;
      g.lineWidth = 1.5;
      g.beginPath();
      const s = this.segments;
      for (let i = 0; i < s.length; i += 4) {
        g.moveTo(this.ox + s[i] * this.scale, this.oy - s[i + 1] * this.scale);
        g.lineTo(this.ox + s[i + 2] * this.scale, this.oy - s[i + 3] * this.scale);
      }
      g.stroke();
    }
    if (st) {
      // Under the cloud: the estimate's uncertainty; over it: its arrow and dot, so that a
      // tight cloud shows around the marker (zoom in to see it).
      this.drawTrajectory(g, st.trajectory);
      if (st.estimate) this.drawUncertainty(g, st.estimate);
      this.drawCloud(g, st.particles);
      if (st.estimate) this.drawEstimate(g, st.estimate);
    }
    if (this.drag && this.drag.kind === 'pose') this.drawPoseArrow(g, this.drag);
    this.drawScaleBar(g, h);
  }

  drawTrajectory(g, t) {
    if (!t || t.length < 2) return;
    g.strokeStyle = COLORS.trajectory;
    g.lineWidth = 2;
    g.lineJoin = 'round';
    g.beginPath();
    for (let i = 0; i < t.length; ++i) {
      const [x, y] = this.mapToCanvas(t[i][0], t[i][1]);
      // A jump of the estimate (a global initialisation settling, a recovery) is no walk: the
      // line breaks there rather than cross walls.
      const jump = i > 0 && Math.hypot(t[i][0] - t[i - 1][0], t[i][1] - t[i - 1][1]) > MAX_STEP_M;
      if (i === 0 || jump) g.moveTo(x, y); else g.lineTo(x, y);
    }
    g.stroke();
  }

  drawCloud(g, p) {
    if (!p || p.n === 0) return;
    const a = p.xyyw;
    g.fillStyle = COLORS.cloud;
    g.strokeStyle = COLORS.cloud;
    g.lineWidth = 1.2;
    const r = 2.5, tick = 7;
    g.beginPath();
    for (let i = 0; i < p.n; ++i) {
      const [x, y] = this.mapToCanvas(a[4 * i], a[4 * i + 1]);
      const yaw = a[4 * i + 2];
      g.moveTo(x, y);
      g.lineTo(x + tick * Math.cos(yaw), y - tick * Math.sin(yaw));
    }
    g.stroke();
    g.beginPath();
    for (let i = 0; i < p.n; ++i) {
      const [x, y] = this.mapToCanvas(a[4 * i], a[4 * i + 1]);
      g.moveTo(x + r, y);
      g.arc(x, y, r, 0, 2 * Math.PI);
    }
    g.fill();
  }

  drawUncertainty(g, e) {
    if (e.x === null || e.y === null) return;
    const [x, y] = this.mapToCanvas(e.x, e.y);
    const yaw = e.yaw || 0;
    // Heading uncertainty: a wedge of ±2σ yaw.
    const sYaw = e.vyaw > 0 ? Math.min(Math.PI, 2 * Math.sqrt(e.vyaw)) : 0;
    if (sYaw > 0.01) {
      g.fillStyle = COLORS.wedge;
      g.beginPath();
      g.moveTo(x, y);
      g.arc(x, y, 42, -yaw - sYaw, -yaw + sYaw);
      g.closePath();
      g.fill();
    }
    // Position covariance: the 2σ ellipse of the x-y block.
    const a = e.cxx || 0, b = e.cxy || 0, c = e.cyy || 0;
    const mid = (a + c) / 2, rad = Math.sqrt(((a - c) / 2) ** 2 + b * b);
    const l1 = Math.max(0, mid + rad), l2 = Math.max(0, mid - rad);
    const theta = 0.5 * Math.atan2(2 * b, a - c);
    g.strokeStyle = COLORS.estimate;
    g.lineWidth = 2;
    g.beginPath();
    g.ellipse(x, y, Math.max(1, 2 * Math.sqrt(l1) * this.scale),
              Math.max(1, 2 * Math.sqrt(l2) * this.scale), -theta, 0, 2 * Math.PI);
    g.stroke();
  }

  drawEstimate(g, e) {
    if (e.x === null || e.y === null) return;
    const [x, y] = this.mapToCanvas(e.x, e.y);
    const yaw = e.yaw || 0;
    this.drawArrow(g, x, y, yaw, 30, COLORS.estimate, 3);
    g.fillStyle = COLORS.estimate;
    g.beginPath();
    g.arc(x, y, 6, 0, 2 * Math.PI);
    g.fill();
    g.strokeStyle = '#ffffff';
    g.lineWidth = 1.5;
    g.stroke();
  }

  drawArrow(g, x, y, yaw, length, color, width) {
    const tx = x + length * Math.cos(yaw), ty = y - length * Math.sin(yaw);
    g.strokeStyle = color;
    g.fillStyle = color;
    g.lineWidth = width;
    g.beginPath();
    g.moveTo(x, y);
    g.lineTo(tx, ty);
    g.stroke();
    const head = 4 * width;
    g.beginPath();
    g.moveTo(tx + head * Math.cos(yaw), ty - head * Math.sin(yaw));
    g.lineTo(tx + head * Math.cos(yaw + 2.5), ty - head * Math.sin(yaw + 2.5));
    g.lineTo(tx + head * Math.cos(yaw - 2.5), ty - head * Math.sin(yaw - 2.5));
    g.closePath();
    g.fill();
  }

  drawPoseArrow(g, d) {
    const dx = d.ex - d.cx, dy = d.cy - d.ey;
    const yaw = Math.hypot(dx, dy) >= 4 ? Math.atan2(dy, dx) : 0;
    this.drawArrow(g, d.cx, d.cy, yaw, Math.max(30, Math.hypot(dx, dy)), COLORS.pose, 3);
    g.fillStyle = COLORS.pose;
    g.beginPath();
    g.arc(d.cx, d.cy, 6, 0, 2 * Math.PI);
    g.fill();
  }

  drawScaleBar(g, h) {
    const metres = niceLength(120 / this.scale);
    const px = metres * this.scale;
    const x0 = 12, y0 = h - 16;
    g.fillStyle = 'rgba(255,255,255,0.85)';
    g.fillRect(x0 - 6, y0 - 18, px + 12, 26);
    g.strokeStyle = COLORS.ink;
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(x0, y0 - 4);
    g.lineTo(x0, y0);
    g.lineTo(x0 + px, y0);
    g.lineTo(x0 + px, y0 - 4);
    g.stroke();
    g.fillStyle = COLORS.ink;
    g.font = '11px sans-serif';
    g.fillText(`${metres} m`, x0 + px / 2 - 10, y0 - 6);
  }
}
