// The node times of a result and what lies at a time t: the interval k (t_k <= t < t_k+1), the
// fraction within it, the control interval and the schedule's action there.

export class Timeline {
  constructor(times, schedule) {
    this.times = times;
    this.t0 = times[0];
    this.t1 = times[times.length - 1];
    this.nodes = times.length;
    this.schedule = schedule || [];
  }

  clamp(t) {
    return Math.min(this.t1, Math.max(this.t0, t));
  }

  // {k, alpha}: t = (1 - alpha) t_k + alpha t_k+1, with k in [0, nodes - 2] (k = 0 for one node).
  locate(t) {
    const ts = this.times;
    if (ts.length < 2) return { k: 0, alpha: 0 };
    t = this.clamp(t);
    let lo = 0;
    let hi = ts.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid;
      else hi = mid;
    }
    const span = ts[lo + 1] - ts[lo];
    return { k: lo, alpha: span > 0 ? (t - ts[lo]) / span : 0 };
  }

  // The node nearest to t.
  nearest(t) {
    const { k, alpha } = this.locate(t);
    return Math.min(this.nodes - 1, alpha > 0.5 ? k + 1 : k);
  }

  // The control interval at t: piecewise constant controls hold on [t_k, t_k+1), the last one
  // also at the final node.
  interval(t) {
    return Math.min(Math.max(this.nodes - 2, 0), this.locate(t).k);
  }

  action(t) {
    const k = this.interval(t);
    for (const s of this.schedule)
      if (k >= s.first_interval && k < s.first_interval + s.intervals) return s.action;
    return null;
  }
}

// Fixed colours of the rope-biped's actions (as belay plot); others from a palette.
const ACTION_COLOURS = { D: "#e6e6e6", L: "#a6cee3", R: "#fdbf6f", F: "#b2df8a" };
const ACTION_PALETTE = ["#cab2d6", "#fb9a99", "#ffff99", "#8dd3c7", "#bebada", "#80b1d3"];

export function actionColours(schedule) {
  const colours = {};
  let next = 0;
  for (const s of schedule || []) {
    if (s.action in colours) continue;
    colours[s.action] =
      ACTION_COLOURS[s.action] || ACTION_PALETTE[next++ % ACTION_PALETTE.length];
  }
  return colours;
}
