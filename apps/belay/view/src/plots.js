// The trajectory plots of the page: one canvas per group of the data (a vector of states,
// controls or a quantity), the schedule's actions as background bands, per-interval values as
// steps, and a cursor at the current time on an overlay canvas. Clicking or dragging in a plot
// moves the time there; clicking a key hides or shows its line.

import { actionColours } from "./timeline.js";

const LINE_COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                      "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
const KIND_NAMES = { state: "state", control: "control, per interval", quantity: "quantity" };
const PAD = { left: 52, right: 8, top: 6, bottom: 18 };

function niceStep(range, count) {
  const raw = range / Math.max(1, count);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

function format(v) {
  const a = Math.abs(v);
  if (a === 0) return "0";
  if (a >= 1e4 || a < 1e-3) return v.toExponential(1);
  return String(Number(v.toPrecision(3)));
}

class Plot {
  constructor(parent, group, timeline, seek) {
    this.group = group;
    this.timeline = timeline;
    this.colours = actionColours(timeline.schedule);
    this.visible = group.components.map(() => true);
    const el = document.createElement("div");
    el.className = "plot";
    const h = document.createElement("h3");
    h.textContent = group.name + " ";
    const kind = document.createElement("span");
    kind.className = "kind";
    kind.textContent = "(" + (KIND_NAMES[group.kind] || group.kind) + ")";
    h.appendChild(kind);
    const frame = document.createElement("div");
    frame.className = "frame";
    this.base = document.createElement("canvas");
    this.overlay = document.createElement("canvas");
    frame.append(this.base, this.overlay);
    const keys = document.createElement("div");
    keys.className = "keys";
    group.components.forEach((c, i) => {
      const key = document.createElement("span");
      const swatch = document.createElement("i");
      swatch.style.background = LINE_COLOURS[i % LINE_COLOURS.length];
      key.append(swatch, document.createTextNode(c.label));
      key.title = c.name + " (click: hide / show)";
      key.addEventListener("click", () => {
        this.visible[i] = !this.visible[i];
        key.classList.toggle("off", !this.visible[i]);
        this.drawBase();
        this.drawCursor(this.cursor);
      });
      keys.appendChild(key);
    });
    el.append(h, frame, keys);
    parent.appendChild(el);
    this.element = el;
    this.cursor = timeline.t0;
    const toTime = (ev) => {
      const r = this.overlay.getBoundingClientRect();
      const w = r.width - PAD.left - PAD.right;
      const f = (ev.clientX - r.left - PAD.left) / Math.max(1, w);
      return timeline.t0 + Math.min(1, Math.max(0, f)) * (timeline.t1 - timeline.t0);
    };
    this.overlay.addEventListener("pointerdown", (ev) => {
      this.overlay.setPointerCapture(ev.pointerId);
      seek(toTime(ev));
    });
    this.overlay.addEventListener("pointermove", (ev) => {
      if (ev.buttons & 1) seek(toTime(ev));
    });
  }

  // Sizes both canvases to their box (device pixels); true if the size changed.
  fit() {
    const r = this.base.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(r.width * dpr));
    const h = Math.max(1, Math.round(r.height * dpr));
    if (this.base.width === w && this.base.height === h) return false;
    for (const c of [this.base, this.overlay]) {
      c.width = w;
      c.height = h;
    }
    this.dpr = dpr;
    return true;
  }

  // The (x, y) of a time and value, in CSS pixels.
  x(t) {
    const w = this.base.width / this.dpr - PAD.left - PAD.right;
    const span = this.timeline.t1 - this.timeline.t0 || 1;
    return PAD.left + ((t - this.timeline.t0) / span) * w;
  }

  y(v) {
    const h = this.base.height / this.dpr - PAD.top - PAD.bottom;
    return PAD.top + (1 - (v - this.lo) / (this.hi - this.lo)) * h;
  }

  range() {
    let lo = Infinity;
    let hi = -Infinity;
    this.group.components.forEach((c, i) => {
      if (!this.visible[i]) return;
      for (const v of c.values)
        if (v !== null && Number.isFinite(v)) {
          lo = Math.min(lo, v);
          hi = Math.max(hi, v);
        }
    });
    if (!Number.isFinite(lo)) {
      lo = -1;
      hi = 1;
    }
    if (hi - lo < 1e-9 * Math.max(1, Math.abs(lo))) {
      const m = Math.max(Math.abs(lo) * 0.05, 1e-3);
      lo -= m;
      hi += m;
    }
    const pad = 0.06 * (hi - lo);
    this.lo = lo - pad;
    this.hi = hi + pad;
  }

  drawBase() {
    this.fit();
    const ctx = this.base.getContext("2d");
    const dpr = this.dpr;
    const W = this.base.width / dpr;
    const H = this.base.height / dpr;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    this.range();
    const tl = this.timeline;
    const times = tl.times;
    // schedule bands
    for (const s of tl.schedule) {
      const a = times[Math.min(s.first_interval, times.length - 1)];
      const b = times[Math.min(s.first_interval + s.intervals, times.length - 1)];
      ctx.fillStyle = this.colours[s.action];
      ctx.globalAlpha = 0.6;
      ctx.fillRect(this.x(a), PAD.top, this.x(b) - this.x(a), H - PAD.top - PAD.bottom);
    }
    ctx.globalAlpha = 1;
    // axes and ticks
    ctx.strokeStyle = "#c8cdd3";
    ctx.fillStyle = "#5c6773";
    ctx.font = "10px system-ui, sans-serif";
    ctx.lineWidth = 1;
    const ystep = niceStep(this.hi - this.lo, 3);
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    for (let v = Math.ceil(this.lo / ystep) * ystep; v <= this.hi; v += ystep) {
      const y = Math.round(this.y(v)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(PAD.left, y);
      ctx.lineTo(W - PAD.right, y);
      ctx.stroke();
      ctx.fillText(format(Math.abs(v) < ystep * 1e-6 ? 0 : v), PAD.left - 4, y);
    }
    const span = tl.t1 - tl.t0;
    if (span > 0) {
      const xstep = niceStep(span, 5);
      ctx.textAlign = "center";
      ctx.textBaseline = "top";
      for (let t = Math.ceil(tl.t0 / xstep) * xstep; t <= tl.t1 + 1e-12; t += xstep)
        ctx.fillText(format(t), this.x(t), H - PAD.bottom + 3);
    }
    ctx.strokeRect(PAD.left + 0.5, PAD.top + 0.5, W - PAD.left - PAD.right - 1,
                   H - PAD.top - PAD.bottom - 1);
    // lines
    ctx.lineWidth = 1.4;
    ctx.lineJoin = "round";
    this.group.components.forEach((c, i) => {
      if (!this.visible[i]) return;
      ctx.strokeStyle = LINE_COLOURS[i % LINE_COLOURS.length];
      ctx.beginPath();
      let pen = false;
      c.values.forEach((v, k) => {
        if (v === null || !Number.isFinite(v) || k >= times.length) {
          pen = false;
          return;
        }
        const y = this.y(v);
        if (this.group.per_interval) {
          const x0 = this.x(times[k]);
          const x1 = this.x(times[Math.min(k + 1, times.length - 1)]);
          if (pen) ctx.lineTo(x0, y);
          else ctx.moveTo(x0, y);
          ctx.lineTo(x1, y);
        } else {
          const x = this.x(times[k]);
          if (pen) ctx.lineTo(x, y);
          else ctx.moveTo(x, y);
        }
        pen = true;
      });
      ctx.stroke();
    });
  }

  valueAt(c, t) {
    const tl = this.timeline;
    if (this.group.per_interval) return c.values[tl.interval(t)];
    const { k, alpha } = tl.locate(t);
    const a = c.values[k];
    const b = c.values[Math.min(k + 1, c.values.length - 1)];
    if (a === null || b === null || a === undefined || b === undefined) return null;
    return a + alpha * (b - a);
  }

  drawCursor(t) {
    this.cursor = t;
    if (!this.dpr) return;
    const ctx = this.overlay.getContext("2d");
    const dpr = this.dpr;
    const H = this.overlay.height / dpr;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, this.overlay.width / dpr, H);
    const x = Math.round(this.x(t)) + 0.5;
    ctx.strokeStyle = "#111";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(x, PAD.top);
    ctx.lineTo(x, H - PAD.bottom);
    ctx.stroke();
    this.group.components.forEach((c, i) => {
      if (!this.visible[i]) return;
      const v = this.valueAt(c, t);
      if (v === null || !Number.isFinite(v)) return;
      ctx.fillStyle = LINE_COLOURS[i % LINE_COLOURS.length];
      ctx.beginPath();
      ctx.arc(x, this.y(v), 2.6, 0, 2 * Math.PI);
      ctx.fill();
    });
  }
}

export class Plots {
  constructor(container, groups, timeline, seek) {
    this.container = container;
    this.plots = groups.map((g) => new Plot(container, g, timeline, seek));
    if (!this.plots.length) container.textContent = "Nothing to plot.";
    this.time = timeline.t0;
    const observer = new ResizeObserver(() => this.redraw());
    observer.observe(container);
  }

  redraw() {
    for (const p of this.plots) {
      p.drawBase();
      p.drawCursor(this.time);
    }
  }

  setTime(t) {
    this.time = t;
    for (const p of this.plots) p.drawCursor(t);
  }
}
