#!/usr/bin/env python3
"""Checks the four rappelling results of scripts/run-rappelling against what the paper reports
(issue 5, docs/rappelling.md): each converged; the jump makes three jumps and collapses the
fourth; stepping alternates feet and shrinks its last L; the gap is crossed in a flight phase;
the climb shortens the rope and raises the body. Then `belay replay --against` evaluates the
paper formulation's own rows on each result.

    check_rappelling.py BELAY OUT_DIR EXAMPLES_DIR

Exit 0 if everything holds, 1 with one line per failed check otherwise. Reads only the results
(no numpy needed).
"""
import json
import subprocess
import sys


def spans(result):
    """(action, duration) of each schedule span, from the node times."""
    t = result["time"]
    return [(s["action"], t[s["first_interval"] + s["intervals"]] - t[s["first_interval"]])
            for s in result["schedule"]]


def stance_nodes(result, foot):
    """Nodes at which the foot does not move (its velocity rows hold)."""
    v = result["quantities"][foot + "_foot_velocity"]
    return [k for k, w in enumerate(v) if w is not None and sum(c * c for c in w) < 1e-12]


def main(belay, out, examples):
    failures = []

    def check(ok, what):
        print(("ok    " if ok else "FAIL  ") + what)
        if not ok:
            failures.append(what)

    results = {}
    for s in ("jump", "step", "gap", "climb"):
        with open(f"{out}/{s}/result.json") as f:
            r = results[s] = json.load(f)
        check(r["status"] == "Solve_Succeeded", f"{s}: {r['status']} after "
              f"{r['stats']['iterations']} iterations")

    jump = spans(results["jump"])
    flights = [d for a, d in jump if a == "F"]
    check(len(flights) == 4 and sum(d > 0.29 for d in flights) == 3 and min(flights) < 0.11,
          "jump: three full flights and the fourth collapsed: " +
          ", ".join(f"{d:.3f}" for d in flights))
    T = results["jump"]["time"][-1]
    check(1.6 < T < 1.9, f"jump: horizon {T:.3f} s close to the paper's 1.74 s")

    step = spans(results["step"])
    check([a for a, _ in step[1:13]] == ["R", "D", "L", "D"] * 3, "step: R, D, L, D alternate")
    check(step[11][1] < 0.06, f"step: the last phase's L shrinks to {step[11][1]:.3f} s")
    T = results["step"]["time"][-1]
    check(2.5 < T < 3.4, f"step: horizon {T:.3f} s close to the paper's 2.90 s")

    gap = results["gap"]
    lo, hi = -2.5, -1.5
    for foot in ("left", "right"):
        z = [p[2] for p in gap["quantities"][foot + "_foot_position"]]
        inside = [k for k in stance_nodes(gap, foot) if lo < z[k] < hi]
        check(not inside, f"gap: no {foot} stance node in the gap ({inside})")
        check(z[0] > hi and z[-1] < lo, f"gap: the {foot} foot from z = {z[0]:.2f} above the "
              f"gap to z = {z[-1]:.2f} below it")
    crossing = [a for a, _ in spans(gap)]
    check("F" in crossing, "gap: the schedule has flight phases to cross with")

    climb = results["climb"]
    rope = climb["states"]["q[16]"]
    base_z = [p[2] for p in climb["quantities"]["base_position"]]
    check(rope[-1] < 0.31 and rope[0] > 1.99, f"climb: rope from {rope[0]:.2f} to {rope[-1]:.2f} m")
    check(base_z[-1] - base_z[0] > 1.5, f"climb: the body rises {base_z[-1] - base_z[0]:.2f} m")

    # The paper formulation's rows on each result. The limits where it gives them (the
    # rope never pushes, the anchor within 1e-6 m, flight feet without force); the feet on the
    # wall within 2 cm (the drift between touch-downs, docs/rappelling.md); the rest within the
    # solvers' tolerances (Ipopt's projection onto the bounds moves rows by ~1e-5).
    limits = {"rope_pull_only": 1e-6, "anchor": 1e-6, "flight": 1e-6, "no_slip": 1e-6,
              "initial_state": 1e-6, "continuity": 1e-5, "contact_surface": 2e-2}
    for s in ("jump", "step", "gap", "climb"):
        rep = subprocess.run([belay, "replay", f"{out}/{s}/result.json", "--against",
                              f"{examples}/{s}.yaml", "--json"], capture_output=True, text=True)
        if rep.returncode not in (0, 1):
            check(False, f"{s}: belay replay --against failed: {rep.stderr.strip()}")
            continue
        report = json.loads(rep.stdout)
        for fam in report["families"]:
            limit = limits.get(fam["family"], 1e-4)
            check(fam["max_violation"] <= limit, f"{s}: paper's {fam['family']} rows within "
                  f"{limit:g}: {fam['max_violation']:.2e}")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
