// The small time-series plot (2D canvas): stacked panels over the last few seconds of source
// time, each with its own auto-scaled y axis. Samples are kept per key for every muscle, so
// changing the selected muscle shows its history at once.

export class SeriesStore {
  constructor(keepMs) {
    this.keepMs = keepMs;
    this.series = new Map(); // key → {t: number[], v: number[]}
    this.newestMs = -Infinity;
  }

  push(key, tMs, value) {
    if (!Number.isFinite(tMs) || !Number.isFinite(value)) return;
    let s = this.series.get(key);
    if (!s) this.series.set(key, (s = { t: [], v: [] }));
    // Samples out of order (a re-sent item) would draw a line backwards: keep time increasing.
    if (s.t.length && tMs <= s.t[s.t.length - 1]) return;
    s.t.push(tMs);
    s.v.push(value);
    if (tMs > this.newestMs) this.newestMs = tMs;
    if (s.t.length > 64 && s.t[0] < tMs - this.keepMs * 1.5) {
      let cut = 0;
      while (s.t[cut] < tMs - this.keepMs) cut++;
      s.t.splice(0, cut);
      s.v.splice(0, cut);
    }
  }

  get(key) {
    return this.series.get(key) || null;
  }

  clear() {
    this.series.clear();
    this.newestMs = -Infinity;
  }
}

function niceStep(range, ticks) {
  const raw = range / ticks;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const n = raw / mag;
  return (n < 1.5 ? 1 : n < 3 ? 2 : n < 7 ? 5 : 10) * mag;
}

export class TimePlot {
  constructor(canvas, windowMs) {
    this.canvas = canvas;
    this.windowMs = windowMs;
    // willReadFrequently keeps this canvas in CPU memory: on software WebGL (SwiftShader) a
    // GPU-rasterised 2D canvas costs the 3D view about half its frame rate.
    this.ctx = canvas.getContext('2d', { willReadFrequently: true });
  }

  fitCanvas() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.round(this.canvas.clientWidth * dpr), h = Math.round(this.canvas.clientHeight * dpr);
    if (this.canvas.width !== w || this.canvas.height !== h) { this.canvas.width = w; this.canvas.height = h; }
    return dpr;
  }

  // panels: [{title, unit, lines: [{label, colour, data: {t, v} | null}]}]; endMs: right edge.
  draw(panels, endMs) {
    const dpr = this.fitCanvas();
    const ctx = this.ctx;
    const W = this.canvas.width / dpr, H = this.canvas.height / dpr;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    ctx.font = '11px system-ui, sans-serif';
    const left = 46, right = 8, axis = 16;
    const panelH = (H - axis) / Math.max(1, panels.length);
    const startMs = endMs - this.windowMs;
    const xOf = (t) => left + ((t - startMs) / this.windowMs) * (W - left - right);
    panels.forEach((panel, i) => this.drawPanel(panel, i * panelH, panelH, left, W - right, startMs, endMs, xOf));
    // Shared time axis: seconds before the newest sample.
    ctx.fillStyle = '#9aa3b0';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const secs = this.windowMs / 1000;
    for (let s = 0; s <= secs; s += secs >= 10 ? 2 : 1) {
      ctx.fillText(s === 0 ? '0 s' : `−${s}`, xOf(endMs - s * 1000), H - axis + 3);
    }
  }

  drawPanel(panel, top, height, x0, x1, startMs, endMs, xOf) {
    const ctx = this.ctx;
    const y0 = top + 16, y1 = top + height - 4; // room above for the title and legend
    let lo = Infinity, hi = -Infinity;
    for (const line of panel.lines) {
      const d = line.data;
      if (!d) continue;
      for (let k = 0; k < d.t.length; k++) {
        if (d.t[k] < startMs) continue;
        if (d.v[k] < lo) lo = d.v[k];
        if (d.v[k] > hi) hi = d.v[k];
      }
    }
    ctx.strokeStyle = '#3a404b';
    ctx.lineWidth = 1;
    ctx.strokeRect(x0 + 0.5, y0 + 0.5, x1 - x0, y1 - y0);
    ctx.textBaseline = 'alphabetic';
    ctx.textAlign = 'left';
    ctx.fillStyle = '#c8ced8';
    ctx.fillText(`${panel.title} (${panel.unit})`, x0, top + 12);
    let lx = x0 + ctx.measureText(`${panel.title} (${panel.unit})`).width + 12;
    for (const line of panel.lines) {
      ctx.fillStyle = line.colour;
      ctx.fillText(line.label, lx, top + 12);
      lx += ctx.measureText(line.label).width + 10;
    }
    if (!(hi >= lo)) {
      ctx.fillStyle = '#6c7480';
      ctx.textAlign = 'center';
      ctx.fillText('no data', (x0 + x1) / 2, (y0 + y1) / 2 + 4);
      return;
    }
    // A flat signal still gets a visible range, else it sits on the frame of the panel.
    const pad = Math.max((hi - lo) * 0.1, Math.abs(hi) * 0.01, 0.5);
    lo -= pad; hi += pad;
    const yOf = (v) => y1 - ((v - lo) / (hi - lo)) * (y1 - y0);
    const step = niceStep(hi - lo, 3);
    ctx.fillStyle = '#9aa3b0';
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    ctx.strokeStyle = '#2a2f37';
    for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
      const y = Math.round(yOf(v)) + 0.5;
      ctx.beginPath(); ctx.moveTo(x0, y); ctx.lineTo(x1, y); ctx.stroke();
      ctx.fillText(Math.abs(v) < step / 2 ? '0' : v.toFixed(step < 1 ? 1 : 0), x0 - 4, y);
    }
    ctx.save();
    ctx.beginPath(); ctx.rect(x0, y0, x1 - x0, y1 - y0); ctx.clip();
    ctx.lineWidth = 1.5;
    for (const line of panel.lines) {
      const d = line.data;
      if (!d || !d.t.length) continue;
      ctx.strokeStyle = line.colour;
      ctx.beginPath();
      let started = false;
      for (let k = 0; k < d.t.length; k++) {
        if (d.t[k] < startMs - 1000) continue;
        const x = xOf(d.t[k]), y = yOf(d.v[k]);
        if (started) ctx.lineTo(x, y); else { ctx.moveTo(x, y); started = true; }
      }
      ctx.stroke();
    }
    ctx.restore();
  }
}
