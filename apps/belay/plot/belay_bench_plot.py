#!/usr/bin/python3
"""Figures of a belay bench sweep (the results.csv that `belay bench` writes).

    belay_bench_plot.py RESULTS.csv OUTDIR [--format png,svg]

For each problem, PROBLEM.* has two panels, solve time and iterations against
the problem's size, one line per combination (transcription/integrator/solver);
repeats are drawn at their median, runs without a result (timeout, crash) as
crosses at the time they were stopped. A problem of one size gets bars instead.
time_vs_variables.* puts every run's solve time against its NLP's number of
variables. Each file written is printed on its own line.

Exit codes: 0 ok, 1 the figures could not be drawn (e.g. no matplotlib), 2 bad input.
"""

import argparse
import csv
import math
import os
import re
import statistics
import sys

FORMATS = ("png", "svg")
NEEDED = ("problem", "size_name", "size", "transcription", "integrator", "solver", "status",
          "variables", "iterations", "solve_time_s", "process_time_s")


def fail(message, code):
    print("belay_bench_plot: " + message, file=sys.stderr)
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


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return math.nan
    return v


def read_rows(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            missing = [c for c in NEEDED if c not in (reader.fieldnames or [])]
            if missing:
                fail("%s: not a belay bench table (no column %s)" % (path, ", ".join(missing)), 2)
            return list(reader)
    except OSError as e:
        fail("%s: cannot read: %s" % (path, e.strerror or e), 2)


def slug(name):
    return re.sub(r"[^A-Za-z0-9_.+-]", "_", name)


def combo(row):
    return "%s/%s/%s" % (row["transcription"], row["integrator"], row["solver"])


def ordered(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def median_or_nan(values):
    values = [v for v in values if math.isfinite(v)]
    return statistics.median(values) if values else math.nan


def has_result(row):
    return math.isfinite(number(row["iterations"]))


def save(plt, fig, out, name, formats):
    for fmt in formats:
        path = os.path.join(out, "%s.%s" % (name, fmt))
        fig.savefig(path, dpi=110)
        print(path)
    plt.close(fig)


def line_panels(plt, rows, sizes, combos, size_label, title):
    """Time and iterations against a numeric size, one line per combination."""
    fig, (ax_t, ax_i) = plt.subplots(1, 2, figsize=(11, 4.2))
    xs = [number(s) for s in sizes]
    log_x = min(xs) > 0 and max(xs) / min(xs) >= 4
    stopped_label = "no result (time when stopped)"
    for c in combos:
        times, iters, stopped = [], [], []
        for s, x in zip(sizes, xs):
            here = [r for r in rows if combo(r) == c and r["size"] == s]
            ok = [r for r in here if has_result(r)]
            times.append(median_or_nan([number(r["solve_time_s"]) for r in ok]))
            iters.append(median_or_nan([number(r["iterations"]) for r in ok]))
            stopped += [(x, number(r["process_time_s"])) for r in here if not has_result(r)]
        line, = ax_t.plot(xs, times, marker="o", label=c)
        ax_i.plot(xs, iters, marker="o", label=c, color=line.get_color())
        if stopped:
            ax_t.plot([p[0] for p in stopped], [p[1] for p in stopped], "x", markersize=9,
                      color=line.get_color(), label=stopped_label)
            stopped_label = None
    for ax, what in ((ax_t, "solve time [s]"), (ax_i, "iterations")):
        ax.set_xlabel(size_label)
        ax.set_ylabel(what)
        ax.grid(True, which="both", alpha=0.3)
        if log_x:
            ax.set_xscale("log")
            ax.set_xticks(xs)
            ax.set_xticklabels(sizes)
            ax.minorticks_off()
    times = [number(r["solve_time_s"]) for r in rows if has_result(r)]
    times = [t for t in times if t > 0]
    if times and max(times) / min(times) >= 10:  # a log axis only where it spans a decade
        ax_t.set_yscale("log")
    ax_t.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def bar_panels(plt, rows, sizes, combos, size_label, title):
    """Time and iterations as bars: sizes along x, one bar per combination."""
    fig, (ax_t, ax_i) = plt.subplots(1, 2, figsize=(11, 4.2))
    width = 0.8 / max(len(combos), 1)
    for k, c in enumerate(combos):
        offsets = [i + (k - (len(combos) - 1) / 2) * width for i in range(len(sizes))]
        times, iters = [], []
        for s in sizes:
            ok = [r for r in rows if combo(r) == c and r["size"] == s and has_result(r)]
            times.append(median_or_nan([number(r["solve_time_s"]) for r in ok]))
            iters.append(median_or_nan([number(r["iterations"]) for r in ok]))
        bars = ax_t.bar(offsets, [0 if math.isnan(t) else t for t in times], width, label=c)
        ax_i.bar(offsets, [0 if math.isnan(i) else i for i in iters], width, label=c,
                 color=bars.patches[0].get_facecolor() if bars.patches else None)
        for x, t in zip(offsets, times):
            if math.isnan(t):
                ax_t.text(x, 0, "no\nresult", ha="center", va="bottom", fontsize=7)
    for ax, what in ((ax_t, "solve time [s]"), (ax_i, "iterations")):
        ax.set_xticks(range(len(sizes)))
        ax.set_xticklabels(sizes if any(sizes) else [""])
        if size_label:
            ax.set_xlabel(size_label)
        ax.set_ylabel(what)
        ax.grid(True, axis="y", alpha=0.3)
    ax_t.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def overview(plt, rows):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    problems = ordered(r["problem"] for r in rows)
    combos = ordered(combo(r) for r in rows)
    markers = "osD^v<>pPX*h"
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for r in rows:
        n, t = number(r["variables"]), number(r["solve_time_s"])
        if not (has_result(r) and n > 0 and t > 0):
            continue
        ax.plot(n, t, markers[problems.index(r["problem"]) % len(markers)],
                color=colours[combos.index(combo(r)) % len(colours)], alpha=0.8)
    for k, p in enumerate(problems):
        ax.plot([], [], markers[k % len(markers)], color="grey", label=p)
    for k, c in enumerate(combos):
        ax.plot([], [], "-", color=colours[k % len(colours)], label=c)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("NLP variables")
    ax.set_ylabel("solve time [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("solve time against NLP size, every run")
    fig.tight_layout()
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results")
    ap.add_argument("outdir")
    ap.add_argument("--format", default="png,svg")
    args = ap.parse_args()
    formats = [f for f in args.format.split(",") if f]
    if not formats or any(f not in FORMATS for f in formats):
        fail("--format: expected png, svg or both, got '%s'" % args.format, 2)
    rows = read_rows(args.results)
    if not rows:
        fail("%s: no runs" % args.results, 2)
    plt = import_pyplot()
    os.makedirs(args.outdir, exist_ok=True)
    for p in ordered(r["problem"] for r in rows):
        mine = [r for r in rows if r["problem"] == p]
        sizes = ordered(r["size"] for r in mine)
        combos = ordered(combo(r) for r in mine)
        size_name = mine[0]["size_name"]
        numeric = all(math.isfinite(number(s)) for s in sizes)
        if len(sizes) >= 2 and numeric:
            fig = line_panels(plt, mine, sizes, combos, size_name, p)
        else:
            fig = bar_panels(plt, mine, sizes, combos, size_name, p)
        save(plt, fig, args.outdir, slug(p), formats)
    save(plt, overview(plt, rows), args.outdir, "time_vs_variables", formats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
