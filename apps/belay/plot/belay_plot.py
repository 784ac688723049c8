#!/usr/bin/python3
"""Figures of a belay result (the result.json that `belay solve` writes).

    belay_plot.py RESULT.json OUTDIR [--format png,svg]
    belay_plot.py --check FILE...

The first form writes, for any result, states.* (every state against time)
and controls.* (every control as steps over its intervals), with the actions
of the schedule as coloured background bands, and dt.* when the horizon has
one dt per interval. For a rope-biped result (foot positions among the
"quantities") it also writes forces_heights.* (wall-normal force and height
of each foot), rope.* (rope length against its goal) and snapshots.* (side
views of the robot against the wall). Each file written is printed on its own
line.

The second form checks figures that were written: a PNG must decode and hold
more than one colour, an SVG must be an SVG document. It exits 1 if one is not.

Exit codes: 0 ok, 1 a figure could not be drawn or a check failed, 2 bad input.
"""

import argparse
import json
import math
import os
import re
import sys

FORMATS = ("png", "svg")
WALL_X = 0.15  # the wall plane x = 0.15; the robot is on the -x side
GAP_Z = (-2.5, -1.5)  # the gap scenario: no footing between these world heights
BODY_HALF_X, BODY_HALF_Z = 0.2, 0.3  # the body box, 0.4 (x) by 0.6 (z)
SNAPSHOTS = 10

# Fixed colours for the rope-biped's actions (D both feet, L left, R right, F flight);
# any other action name takes the next colour of ACTION_PALETTE.
ACTION_COLOURS = {"D": "#e6e6e6", "L": "#a6cee3", "R": "#fdbf6f", "F": "#b2df8a"}
ACTION_PALETTE = ["#cab2d6", "#fb9a99", "#ffff99", "#8dd3c7", "#bebada", "#80b1d3", "#fccde5"]
ACTION_LABELS = {"D": "D (double stance)", "L": "L (left foot)", "R": "R (right foot)",
                 "F": "F (flight)"}


class BadInput(Exception):
    pass


def fail(message, code):
    print("belay_plot: " + message, file=sys.stderr)
    sys.exit(code)


def import_pyplot():
    try:
        import matplotlib
    except ImportError:
        fail("matplotlib is not installed for " + sys.executable +
             " (Debian: apt-get install python3-matplotlib)", 1)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


# ---- reading the result ---------------------------------------------------------------------


def number(v):
    """A JSON value as a float: null and non-numbers become NaN."""
    if isinstance(v, bool) or v is None:
        return math.nan
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str):
        try:
            return float(v)  # "inf", "-inf", "nan" as the config writes them
        except ValueError:
            return math.nan
    return math.nan


def natural_key(name):
    """Sorts "q[2]" before "q[10]" (result.json keeps its keys in character order)."""
    return [(0, int(part), "") if part.isdigit() else (1, 0, part.lower())
            for part in re.split(r"(\d+)", name)]


def numbers(seq):
    return [number(v) for v in seq] if isinstance(seq, list) else []


def load_result(path):
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as e:
        raise BadInput("%s: cannot read: %s" % (path, e.strerror or e))
    except ValueError as e:
        raise BadInput("%s: not JSON: %s" % (path, e))
    if not isinstance(data, dict) or not str(data.get("format", "")).startswith("belay-result/"):
        raise BadInput("%s: not a belay result (no \"format\": \"belay-result/...\")" % path)
    return data


def schedule_from_config(config):
    """The spans of the config's schedule section (results written before the "schedule" key):
    each entry is one action or a phase of actions, for `intervals` each, `repeat` times."""
    spans, first = [], 0
    entries = config.get("schedule") if isinstance(config, dict) else None
    for entry in entries if isinstance(entries, list) else []:
        if not isinstance(entry, dict) or not isinstance(entry.get("intervals"), int):
            return []
        actions = [entry["action"]] if "action" in entry else entry.get("actions")
        repeat = entry.get("repeat", 1)
        if not isinstance(actions, list) or not isinstance(repeat, int):
            return []
        for _ in range(repeat):
            for a in actions:
                spans.append({"action": str(a), "first_interval": first,
                              "intervals": entry["intervals"]})
                first += entry["intervals"]
    return spans


class Result:
    """The parts of a result.json the figures need, as plain lists of floats."""

    def __init__(self, data, path):
        self.path = path
        self.data = data
        states, controls = data.get("states"), data.get("controls")
        states = states if isinstance(states, dict) else {}
        controls = controls if isinstance(controls, dict) else {}
        self.states = {k: numbers(states[k]) for k in sorted(states, key=natural_key)}
        self.controls = {k: numbers(controls[k]) for k in sorted(controls, key=natural_key)}
        n_nodes = max([len(v) for v in self.states.values()] + [0])
        n_intervals = max([len(v) for v in self.controls.values()] + [0])
        time = numbers(data.get("time") or [])
        dt = self.controls.get("dt", [])
        if (not time or any(math.isnan(t) for t in time)) and dt and all(map(math.isfinite, dt)):
            time = [0.0]
            for d in dt:
                time.append(time[-1] + d)  # no node times: the dt's give them
        if not time or any(math.isnan(t) for t in time):
            time = [float(k) for k in range(max(n_nodes, n_intervals + 1))]
            self.time_label = "node"
        else:
            self.time_label = "time [s]"
        self.time = time
        self.n_intervals = len(time) - 1
        config = data.get("config")
        self.config = config if isinstance(config, dict) else {}
        self.schedule = []
        spans = data.get("schedule")
        if not isinstance(spans, list):
            spans = schedule_from_config(self.config)
        for span in spans:
            if not isinstance(span, dict):
                continue
            try:
                first, count = int(span["first_interval"]), int(span["intervals"])
            except (KeyError, TypeError, ValueError):
                continue
            self.schedule.append((str(span.get("action", "?")), first, count))
        quantities = data.get("quantities")
        self.quantities = quantities if isinstance(quantities, dict) else {}
        self.action_colours = {}
        for action, _, _ in self.schedule:
            if action not in self.action_colours:
                if action in ACTION_COLOURS:
                    self.action_colours[action] = ACTION_COLOURS[action]
                else:
                    used = len([a for a in self.action_colours if a not in ACTION_COLOURS])
                    self.action_colours[action] = ACTION_PALETTE[used % len(ACTION_PALETTE)]

    def title(self, what):
        name = os.path.splitext(os.path.basename(str(self.data.get("config_file", ""))))[0]
        stats = self.data.get("stats") or {}
        parts = [str(self.data.get("status", "unknown status"))]
        if isinstance(stats.get("iterations"), int):
            parts.append("%d iterations" % stats["iterations"])
        obj = number(stats.get("objective"))
        if not math.isnan(obj):
            parts.append("objective %.6g" % obj)
        head = "%s: %s" % (name, what) if name else what
        return head + "\n" + ", ".join(parts)

    def interval_time(self, k):
        return self.time[min(k, len(self.time) - 1)]

    def quantity(self, name, node):
        """Quantity `name` at `node` as a list of floats, or None."""
        values = self.quantities.get(name)
        if not isinstance(values, list) or node >= len(values):
            return None
        if not isinstance(values[node], list):
            return None
        v = numbers(values[node])
        return None if any(math.isnan(x) for x in v) else v

    def quantity_component(self, name, i):
        values = self.quantities.get(name)
        if not isinstance(values, list):
            return None
        out = []
        for node in range(len(values)):
            v = self.quantity(name, node)
            out.append(v[i] if v is not None and i < len(v) else math.nan)
        return out

    def is_rope_biped(self):
        return all(isinstance(self.quantities.get(q), list)
                   for q in ("left_foot_position", "right_foot_position"))

    def terms(self):
        """The config's terms: a list, or a map of named terms (null entries removed)."""
        terms = self.config.get("terms")
        if isinstance(terms, dict):
            terms = list(terms.values())
        return [t for t in terms if isinstance(t, dict)] if isinstance(terms, list) else []

    def has_gap(self):
        return self.gap() is not None

    def gap(self):
        """The world z range without footing, from a term with surface: gap; None if none."""
        for t in self.terms():
            options = t.get("options")
            if isinstance(options, dict) and options.get("surface") == "gap":
                g = options.get("gap")
                if isinstance(g, dict):
                    g = [g.get("lower"), g.get("upper")]
                g = numbers(g) if isinstance(g, list) else []
                if len(g) == 2 and all(map(math.isfinite, g)) and g[0] < g[1]:
                    return tuple(g)
                return GAP_Z
        return None

    def wall_x(self):
        """The wall plane x = c of the contact surface terms (normal along x), else 0.15."""
        for t in self.terms():
            options = t.get("options")
            if not isinstance(options, dict) or "surface" not in options:
                continue
            n = numbers(options.get("normal", [1.0, 0.0, 0.0]))
            d = number(options.get("offset", -WALL_X))
            if len(n) == 3 and n[0] != 0 and n[1] == 0 and n[2] == 0 and math.isfinite(d):
                return -d / n[0]
        return WALL_X

    def components(self, name):
        """The scalar variable names a term's `variables` entry stands for."""
        for group in (self.states, self.controls):
            if name in group:
                return [name]
            parts = [k for k in group if k.startswith(name + "[")]
            if parts:
                return parts
        return [name]

    def goal_of(self, variable):
        """The reference of a tracking term on `variable`: per node values, or None."""
        n_nodes = len(self.time)
        for t in self.terms():
            options = t.get("options")
            if t.get("plugin") != "tracking" or not isinstance(options, dict):
                continue
            names = options.get("variables")
            if not isinstance(names, list):
                continue
            expanded = [c for n in names for c in self.components(str(n))]
            if variable not in expanded:
                continue
            i = expanded.index(variable)
            ref = options.get("reference")

            def pick(row):
                row = numbers(row)
                if len(row) == len(expanded):
                    return row[i]
                return row[0] if len(row) == 1 else math.nan

            if isinstance(ref, list) and ref and isinstance(ref[0], list):
                goal = [pick(row) for row in ref]
                return (goal + [math.nan] * n_nodes)[:n_nodes]
            if isinstance(ref, list):
                return [pick(ref)] * n_nodes
            return [number(ref)] * n_nodes
        return None


def _rope_biped_labels():
    xyz = ("x", "y", "z")
    labels = {}
    for i, what in enumerate(["base " + a for a in xyz] + ["base quat " + a for a in "xyzw"] +
                             ["left leg " + a for a in xyz] + ["right leg " + a for a in xyz] +
                             ["rope ball " + a for a in xyz] + ["rope length"]):
        labels["q[%d]" % i] = what
    rates = (["base lin " + a for a in xyz] + ["base ang " + a for a in xyz] +
             ["left leg " + a for a in xyz] + ["right leg " + a for a in xyz] +
             ["rope ball " + a for a in xyz] + ["rope length"])
    for i, what in enumerate(rates):
        labels["v[%d]" % i] = what
        labels["a[%d]" % i] = what
    for force in ("F_left", "F_right", "F_rope"):
        for i, a in enumerate(xyz):
            labels["%s[%d]" % (force, i)] = "world " + a + " [N]"
    labels["dt"] = "interval length [s]"
    return labels


ROPE_BIPED_LABELS = _rope_biped_labels()


# ---- drawing helpers ------------------------------------------------------------------------


def shade_actions(ax, res):
    for action, first, count in res.schedule:
        t0, t1 = res.interval_time(first), res.interval_time(first + count)
        ax.axvspan(t0, t1, color=res.action_colours[action], alpha=0.7, lw=0, zorder=0)


def action_legend(fig, res, plt):
    if not res.schedule:
        return
    handles = [plt.matplotlib.patches.Patch(color=c, label=ACTION_LABELS.get(a, a))
               for a, c in res.action_colours.items()]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), frameon=False,
               title="actions")


def title(fig, text, fontsize=10):
    """The figure's title, 0.1 inch below the top edge whatever the figure's height."""
    fig.suptitle(text, fontsize=fontsize, y=1 - 0.1 / fig.get_size_inches()[1], va="top")


def layout(fig, res, legend=True):
    """Tight layout leaving room for the two-line title and the legend of actions."""
    height = fig.get_size_inches()[1]
    fig.tight_layout()
    bottom = 0.55 + (0.6 if legend and res.schedule else 0.0)
    fig.subplots_adjust(top=1 - 0.85 / height, bottom=bottom / height)


def step(ax, res, values, **kw):
    """Draws per-interval values as steps over the node times."""
    edges = res.time[: len(values) + 1]
    if len(edges) != len(values) + 1:
        edges = list(range(len(values) + 1))
    ax.stairs(values, edges, baseline=None, **kw)


def grid_shape(n):
    cols = 1 if n <= 1 else 2 if n <= 4 else 3 if n <= 9 else 4
    return max(1, math.ceil(n / cols)), cols


def variables_figure(plt, res, names, series, per_interval, what):
    rows, cols = grid_shape(len(names))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols + 0.6, 2.3 * rows + 1.6),
                             sharex=True, squeeze=False)
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    for ax, name in zip(axes.flat, names):
        shade_actions(ax, res)
        values = series[name]
        if per_interval:
            step(ax, res, values, color="C0", lw=1.4)
        else:
            ax.plot(res.time[: len(values)], values, color="C0", lw=1.4)
        label = ROPE_BIPED_LABELS.get(name) if res.is_rope_biped() else None
        ax.set_title("%s  (%s)" % (name, label) if label else name, fontsize=9)
        ax.tick_params(labelsize=8)
        ax.grid(True, alpha=0.3)
    for c in range(cols):
        used = [r for r in range(rows) if r * cols + c < len(names)]
        if used:
            axes[used[-1]][c].set_xlabel(res.time_label, fontsize=8)
            axes[used[-1]][c].xaxis.set_tick_params(labelbottom=True)
    title(fig, res.title(what), fontsize=10)
    layout(fig, res)
    action_legend(fig, res, plt)
    return fig


def dt_figure(plt, res):
    dt = res.controls["dt"]
    fig, ax = plt.subplots(figsize=(9, 3.8))
    colours = []
    for k in range(len(dt)):
        colour = "C0"
        for action, first, count in res.schedule:
            if first <= k < first + count:
                colour = res.action_colours[action]
        colours.append(colour)
    ax.bar(range(len(dt)), dt, width=0.9, color=colours, edgecolor="0.35", lw=0.4)
    bounds = (res.config.get("horizon") or {}).get("dt_bounds")
    if isinstance(bounds, list) and len(bounds) == 2:
        for b in numbers(bounds):
            if math.isfinite(b):
                ax.axhline(b, color="0.3", ls="--", lw=0.8)
    total = sum(d for d in dt if math.isfinite(d))
    ax.set_xlabel("interval")
    ax.set_ylabel("dt [s]")
    ax.set_title("dt per interval (sum %.4g s; dashed: bounds)" % total, fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    title(fig, res.title("interval lengths"), fontsize=10)
    layout(fig, res)
    action_legend(fig, res, plt)
    return fig


# ---- rope-biped figures ---------------------------------------------------------------------


def forces_heights_figure(plt, res):
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.4), sharex=True, squeeze=False)
    gap = res.gap()
    for c, (foot, force) in enumerate((("left", "F_left[0]"), ("right", "F_right[0]"))):
        ax_f, ax_z = axes[0][c], axes[1][c]
        shade_actions(ax_f, res)
        shade_actions(ax_z, res)
        if force in res.controls:
            step(ax_f, res, [-f for f in res.controls[force]], color="C3", lw=1.5)
        else:
            ax_f.text(0.5, 0.5, "no %s in the controls" % force, ha="center",
                      transform=ax_f.transAxes)
        ax_f.set_title("%s foot: wall-normal force -%s" % (foot, force), fontsize=9)
        ax_f.set_ylabel("force [N]")
        z = res.quantity_component("%s_foot_position" % foot, 2) or []
        ax_z.plot(res.time[: len(z)], z, color="C0", lw=1.5, marker=".", ms=3)
        if gap:
            ax_z.axhspan(gap[0], gap[1], color="k", alpha=0.12, lw=0, label="gap")
            ax_z.legend(loc="best", fontsize=8)
        ax_z.set_title("%s foot: height (world z)" % foot, fontsize=9)
        ax_z.set_ylabel("z [m]")
        ax_z.set_xlabel(res.time_label)
        for ax in (ax_f, ax_z):
            ax.grid(True, alpha=0.3)
    title(fig, res.title("foot forces and heights"), fontsize=10)
    layout(fig, res)
    action_legend(fig, res, plt)
    return fig


def rope_figure(plt, res):
    fig, ax = plt.subplots(figsize=(8, 4.2))
    shade_actions(ax, res)
    length = res.states.get("q[16]", [])
    ax.plot(res.time[: len(length)], length, color="C0", lw=1.8, label="rope length q[16]")
    goal = res.goal_of("q[16]")
    if goal is None:
        print("belay_plot: no goal for the rope length: no tracking term on q[16] in the config",
              file=sys.stderr)
    if goal is not None and any(math.isfinite(g) for g in goal):
        ax.plot(res.time[: len(goal)], goal, color="C3", ls="--", lw=1.4, label="goal")
    ax.set_xlabel(res.time_label)
    ax.set_ylabel("q[16] [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    title(fig, res.title("rope length" + ("" if goal is not None else " (no goal found)")),
                 fontsize=10)
    layout(fig, res)
    action_legend(fig, res, plt)
    return fig


def rotation(qx, qy, qz, qw):
    """The rotation matrix of the unit quaternion (x, y, z, w), as rows."""
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw) or 1.0
    x, y, z, w = qx / n, qy / n, qz / n, qw / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def snapshot_nodes(res):
    t = res.time
    if len(t) <= SNAPSHOTS:
        return list(range(len(t)))
    nodes = []
    for i in range(SNAPSHOTS):
        target = t[0] + (t[-1] - t[0]) * i / (SNAPSHOTS - 1)
        k = min(range(len(t)), key=lambda j: abs(t[j] - target))
        if k not in nodes:
            nodes.append(k)
    return nodes


def snapshots_figure(plt, res):
    fig, ax = plt.subplots(figsize=(6.4, 8.4))
    cmap = plt.get_cmap("viridis")
    wall_x = res.wall_x()
    nodes = snapshot_nodes(res)
    xs, zs = [wall_x], []
    base = ["q[%d]" % i for i in range(7)]
    have_base = all(b in res.states for b in base)
    for i, k in enumerate(nodes):
        frac = i / max(1, len(nodes) - 1)
        colour = cmap(0.9 * frac)
        alpha = 0.3 + 0.7 * frac
        p = None
        if have_base:
            q = [res.states[b][k] if k < len(res.states[b]) else math.nan for b in base]
            if all(math.isfinite(v) for v in q):
                p = q[:3]
                r = rotation(*q[3:7])
                corners = [(sx * BODY_HALF_X, sz * BODY_HALF_Z)
                           for sx, sz in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
                px = [p[0] + r[0][0] * cx + r[0][2] * cz for cx, cz in corners]
                pz = [p[2] + r[2][0] * cx + r[2][2] * cz for cx, cz in corners]
                ax.fill(px, pz, facecolor=colour, edgecolor=colour, alpha=0.25 * alpha, lw=0)
                ax.plot(px + px[:1], pz + pz[:1], color=colour, alpha=alpha, lw=1.3)
                xs += px
                zs += pz
        for foot in ("left", "right"):
            f = res.quantity("%s_foot_position" % foot, k)
            if f is None:
                continue
            if p is not None:
                ax.plot([p[0], f[0]], [p[2], f[2]], color=colour, alpha=alpha, lw=1.6)
            ax.plot([f[0]], [f[2]], "o", color=colour, alpha=alpha, ms=5,
                    mec="k" if foot == "left" else colour, mew=0.6)
            xs.append(f[0])
            zs.append(f[2])
        m, a = res.quantity("master_point_position", k), res.quantity("anchor_position", k)
        if m is not None and a is not None:
            ax.plot([m[0], a[0]], [m[2], a[2]], color="0.45", alpha=alpha, lw=0.9, ls="-")
            xs += [m[0], a[0]]
            zs += [m[2], a[2]]
            if i == len(nodes) - 1:
                ax.plot([a[0]], [a[2]], "x", color="k", ms=7, label="rope anchor")
    if not zs:
        zs = [-1.0, 1.0]
    z_lo, z_hi = min(zs) - 0.3, max(zs) + 0.3
    x_lo, x_hi = min(xs) - 0.3, max(max(xs), wall_x) + 0.25
    gap = res.gap()
    wall = dict(color="k", lw=2.5)
    if gap:
        z_lo, z_hi = min(z_lo, gap[0] - 0.2), max(z_hi, gap[1] + 0.2)
        ax.plot([wall_x, wall_x], [max(gap[1], z_lo), max(gap[1], z_hi)], **wall)
        ax.plot([wall_x, wall_x], [min(gap[0], z_lo), min(gap[0], z_hi)], **wall)
        ax.axhspan(gap[0], gap[1], xmin=0, xmax=1, color="r", alpha=0.08, lw=0,
                   label="gap (no footing)")
    else:
        ax.axvline(wall_x, **wall)
    ax.axvspan(wall_x, x_hi, color="0.85", lw=0, zorder=0)
    ax.text(wall_x + 0.02, z_hi - 0.05, "wall\nx = %.2f" % wall_x, va="top", fontsize=8)
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(z_lo, z_hi)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower left", fontsize=8)
    if len(nodes) > 1:
        norm = plt.matplotlib.colors.Normalize(res.time[nodes[0]], res.time[nodes[-1]])
        sm = plt.matplotlib.cm.ScalarMappable(
            norm=norm, cmap=plt.matplotlib.colors.ListedColormap(
                [cmap(0.9 * i / 255) for i in range(256)]))
        fig.colorbar(sm, ax=ax, shrink=0.6, label="snapshot " + res.time_label)
    title(fig, res.title("side view, %d snapshots (left foot: dark edge)" % len(nodes)),
                 fontsize=10)
    layout(fig, res, legend=False)
    return fig


# ---- the figures of a result ----------------------------------------------------------------


def figures(plt, res):
    out = []
    if res.states:
        out.append(("states", lambda: variables_figure(
            plt, res, list(res.states), res.states, False, "states")))
    if res.controls:
        out.append(("controls", lambda: variables_figure(
            plt, res, list(res.controls), res.controls, True, "controls (per interval)")))
    if "dt" in res.controls:
        out.append(("dt", lambda: dt_figure(plt, res)))
    if res.is_rope_biped():
        out.append(("forces_heights", lambda: forces_heights_figure(plt, res)))
        if "q[16]" in res.states:
            out.append(("rope", lambda: rope_figure(plt, res)))
        out.append(("snapshots", lambda: snapshots_figure(plt, res)))
    return out


def plot(result_path, outdir, formats):
    data = load_result(result_path)
    res = Result(data, result_path)
    plt = import_pyplot()
    os.makedirs(outdir, exist_ok=True)
    written = 0
    for stem, draw in figures(plt, res):
        fig = draw()
        for ext in formats:
            path = os.path.join(outdir, "%s.%s" % (stem, ext))
            fig.savefig(path, dpi=110 if ext == "png" else None)
            print(path)
            written += 1
        plt.close(fig)
    if written == 0:
        raise BadInput("%s: no states or controls to plot" % result_path)


# ---- checking written figures ---------------------------------------------------------------


def check(paths):
    ok = True
    for path in paths:
        problem = None
        if not os.path.isfile(path):
            problem = "missing"
        elif path.endswith(".png"):
            plt = import_pyplot()
            import numpy as np
            try:
                img = plt.imread(path)
            except Exception as e:  # any decoding error
                problem = "does not decode: %s" % e
            else:
                pixels = img.reshape(-1, img.shape[-1]) if img.ndim == 3 else img.reshape(-1, 1)
                colours = len(np.unique(pixels, axis=0))
                if img.shape[0] < 100 or img.shape[1] < 100:
                    problem = "only %dx%d pixels" % (img.shape[1], img.shape[0])
                elif colours < 3:
                    problem = "blank (%d colours)" % colours
        elif path.endswith(".svg"):
            with open(path, encoding="utf-8", errors="replace") as f:
                text = f.read()
            if "<svg" not in text or text.count("<path") + text.count("<use") < 5:
                problem = "not an SVG drawing"
        else:
            problem = "neither .png nor .svg"
        if problem:
            print("%s: %s" % (path, problem), file=sys.stderr)
            ok = False
        else:
            print("%s: ok" % path)
    return ok


def main(argv):
    parser = argparse.ArgumentParser(description="Figures of a belay result.json")
    parser.add_argument("--check", action="store_true", help="check written figure files")
    parser.add_argument("--format", default="png,svg", help="comma-separated: png, svg")
    parser.add_argument("paths", nargs="+", help="RESULT.json OUTDIR, or with --check: files")
    args = parser.parse_args(argv)
    if args.check:
        return 0 if check(args.paths) else 1
    if len(args.paths) != 2:
        parser.error("expected RESULT.json and OUTDIR")
    formats = [f.strip().lower() for f in args.format.split(",") if f.strip()]
    bad = [f for f in formats if f not in FORMATS]
    if bad or not formats:
        fail("unknown format '%s' (png, svg)" % ",".join(bad), 2)
    try:
        plot(args.paths[0], args.paths[1], formats)
    except BadInput as e:
        fail(str(e), 2)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
