#!/usr/bin/python3
"""Robustness tests of the belay command line (issue 16), run by CTest with /usr/bin/python3.

    robust_test.py --belay BELAY --source DIR --work DIR CASE

CASE is one of
  interrupt    SIGINT during a long `belay solve`: exit 130, result.json marked interrupted with
               the last iterate and multipliers, `belay replay` of it evaluates every row and
               exits 1 (as for a failed solve), `belay solve --warm-start` resumes from it;
  sigterm      the same with SIGTERM: exit 143;
  time-limit   `belay solve --time-limit 2`: exit 124, status time_limit, within the limit;
  reproducible the same config solved twice: bitwise the same decision vector and objective,
               and result.json's environment (belay version, plugin versions, BLAS);
  hostile      a URDF nested 10^5 deep, a YAML config nested 10^5 deep and a result.json nested
               10^5 deep (all generated here): exit 2 and a message naming the file and limit.
"""

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

# A solve that runs far longer than the test waits: B4's hanging chain, n = 16 (about 20 s with
# Ipopt; n = 8 took 1.9 s on one machine, within the 2 s time limit of case_time_limit).
LONG = "benchmarks/problems/hanging_chain_n16.yaml"
ITER_ROW = re.compile(r"^\s*(\d+)r?\s+([-+]?\d\.\d+e[-+]\d+)\s")


def run(cmd, **kw):
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    sys.stdout.write(p.stdout[-4000:])
    sys.stdout.write(p.stderr[-4000:])
    return p


def expect(cond, message):
    if not cond:
        print("FAILED: " + message, flush=True)
        sys.exit(1)
    print("ok: " + message, flush=True)


def iteration_rows(text):
    return [(int(m.group(1)), float(m.group(2)))
            for m in (ITER_ROW.match(l) for l in text.splitlines()) if m]


def solve_and_signal(a, sig, out):
    """Starts the long solve, waits for 3 iteration rows, sends sig; returns (rc, output)."""
    shutil.rmtree(out, ignore_errors=True)
    # Line-buffered stdout (Ipopt prints with C stdio), so that the rows arrive as printed.
    cmd = ["stdbuf", "-oL", a.belay, "solve", os.path.join(a.source, LONG), "-o", out]
    print("$ " + " ".join(cmd), flush=True)
    # stdbuf preloads its library, which ASan (the sanitizer build) refuses unless told not to check.
    env = dict(os.environ)
    env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":verify_asan_link_order=0"
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    lines, rows, sent = [], 0, None
    deadline = time.time() + 240
    for line in p.stdout:
        lines.append(line)
        if ITER_ROW.match(line):
            rows += 1
        if rows == 3 and sent is None:
            p.send_signal(sig)
            sent = time.time()
        if time.time() > deadline:
            p.kill()
            break
    rc = p.wait()
    text = "".join(lines)
    sys.stdout.write(text[-3000:])
    expect(sent is not None, "the solve printed 3 iterations before ending")
    print(f"stopped {time.time() - sent:.2f} s after the signal", flush=True)
    return rc, text


def check_stopped_result(out, status):
    with open(os.path.join(out, "result.json")) as f:
        r = json.load(f)
    expect(r["status"] == status, f"result.json status is {status} (got {r['status']})")
    expect(r["success"] is False, "result.json success is false")
    expect(r["solver_status"] == "User_Requested_Stop", "the backend's status is kept")
    n, m = r["nlp"]["variables"], r["nlp"]["constraints"]
    expect(len(r["decision_vector"]) == n and all(isinstance(v, float) for v in r["decision_vector"]),
           "the last iterate is complete (every variable a number)")
    expect(len(r["multipliers"]["constraints"]) == m and len(r["multipliers"]["bounds"]) == n,
           "the multipliers are complete")
    expect(r["stats"]["iterations"] >= 2, "the last iterate is not the start")
    return r


def case_interrupt(a, sig=signal.SIGINT, code=130):
    config = os.path.join(a.source, LONG)
    out = os.path.join(a.work, "interrupt" if sig == signal.SIGINT else "sigterm")
    rc, text = solve_and_signal(a, sig, out)
    expect(rc == code, f"exit code {code} (got {rc})")
    expect("marked interrupted" in text, "the summary says the result is marked interrupted")
    r = check_stopped_result(out, "interrupted")
    if sig != signal.SIGINT:
        return
    result = os.path.join(out, "result.json")
    # Replay: exits 1 as for a failed solve (the iterate is not feasible yet), every row evaluated.
    p = run([a.belay, "replay", result, "--json"])
    expect(p.returncode == 1, f"belay replay exits 1 (got {p.returncode})")
    rep = json.loads(p.stdout)
    rows = sum(f["rows"] for f in rep["families"])
    expect(rows == r["nlp"]["constraints"], f"replay evaluated every row ({rows})")
    # Resume: the warm-started solve starts at the interrupted iterate (its iteration 0 is the
    # saved objective, not the cold start's).
    cold = run([a.belay, "solve", config, "-o", os.path.join(a.work, "cold"),
                "--set", "solver.options.max_iter=0"])
    resumed = run([a.belay, "solve", config, "-o", os.path.join(a.work, "resumed"),
                   "--warm-start", result, "--warm-duals", "--set", "solver.options.max_iter=2"])
    expect(resumed.returncode in (0, 1), f"the resumed solve ran (exit {resumed.returncode})")
    expect("warm start from " + result in resumed.stdout, "it says where it starts from")
    f_saved = r["stats"]["objective"]
    f_cold = iteration_rows(cold.stdout)[0][1]
    f_resumed = iteration_rows(resumed.stdout)[0][1]
    print(f"objective: saved {f_saved:.8e}, resumed iteration 0 {f_resumed:.8e}, "
          f"cold iteration 0 {f_cold:.8e}")
    expect(abs(f_resumed - f_saved) <= 1e-6 * max(1.0, abs(f_saved)),
           "the resumed solve starts at the saved objective")
    expect(abs(f_cold - f_saved) > 1e-3 * max(1.0, abs(f_saved)),
           "the cold start is elsewhere (the check above can fail)")
    with open(os.path.join(a.work, "resumed", "result.json")) as f:
        expect(json.load(f)["warm_start"]["file"] == result, "the resumed result names its start")


def case_time_limit(a):
    out = os.path.join(a.work, "time_limit")
    shutil.rmtree(out, ignore_errors=True)
    start = time.time()
    p = run([a.belay, "solve", os.path.join(a.source, LONG), "-o", out, "--time-limit", "2"])
    took = time.time() - start
    expect(p.returncode == 124, f"exit code 124 (got {p.returncode})")
    expect(took < 60, f"ended soon after the limit ({took:.1f} s)")
    r = check_stopped_result(out, "time_limit")
    expect(r["stats"]["wall_time"] >= 2, "the solve ran until the limit")


def case_reproducible(a):
    config = os.path.join(a.source, "tests/cli/data/good.yaml")
    results = []
    for k in range(2):
        out = os.path.join(a.work, f"repro{k}")
        p = run([a.belay, "solve", config, "-o", out])
        expect(p.returncode == 0, "the solve converged")
        with open(os.path.join(out, "result.json")) as f:
            results.append(json.load(f))
    x0, x1 = results[0]["decision_vector"], results[1]["decision_vector"]
    # JSON numbers are written to round-trip exactly: equal floats are equal bits.
    expect(len(x0) > 10 and x0 == x1, "bitwise the same decision vector")
    expect(results[0]["stats"]["objective"] == results[1]["stats"]["objective"],
           "bitwise the same objective")
    env = results[0]["environment"]
    v = run([a.belay, "--version"]).stdout.split()[-1]
    expect(env["belay_version"] == v, f"the belay version is recorded ({v})")
    expect(all(p["version"] for p in results[0]["plugins"]), "every plugin's version is recorded")
    expect(len(env["blas"]) >= 1 and all(os.path.isabs(b) for b in env["blas"]),
           f"the BLAS in use is recorded by its path ({env['blas']})")


def case_hostile(a):
    os.makedirs(a.work, exist_ok=True)
    # The URDF: the rope-biped's <link name="base_link"> repeated (10^5 times: 2.6 MB).
    deep_urdf = os.path.join(a.work, "deep.urdf")
    with open(deep_urdf, "w") as f:
        f.write('<?xml version="1.0"?>\n<robot name="rope_biped">\n')
        f.write('  <link name="base_link">\n' * 100000)
    p = run([a.belay, "model", "--urdf", deep_urdf])
    expect(p.returncode == 2, f"belay model: exit 2 (got {p.returncode})")
    expect(deep_urdf in p.stderr and "nested deeper than 64 levels" in p.stderr,
           "belay model names the file and the depth limit")
    # belay view --urdf reads its URDF itself: the same limit (where belay has its viewer).
    if run([a.belay, "view", "--help"]).returncode == 0:
        result = os.path.join(a.source, "tests/view/data/cart_pole.json")
        p = run([a.belay, "view", result, "--urdf", deep_urdf, "-o",
                 os.path.join(a.work, "v.html")])
        expect(p.returncode == 2, f"belay view --urdf: exit 2 (got {p.returncode})")
        expect(deep_urdf in p.stderr and "nested deeper than 64 levels" in p.stderr,
               "belay view names the file and the depth limit")
    deep_yaml = os.path.join(a.work, "deep.yaml")
    with open(deep_yaml, "w") as f:
        f.write("model: " + "[" * 100000 + "]" * 100000 + "\n")
    p = run([a.belay, "check", deep_yaml])
    expect(p.returncode == 2, f"belay check: exit 2 (got {p.returncode})")
    expect(deep_yaml in p.stderr and "nested deeper than 64 levels" in p.stderr,
           "belay check names the file and the depth limit")
    deep_json = os.path.join(a.work, "deep.json")
    with open(deep_json, "w") as f:
        f.write('{"format": "belay-result/1", "x": ' + "[" * 100000 + "]" * 100000 + "}")
    for cmd in (["replay", deep_json], ["plot", deep_json]):
        p = run([a.belay] + cmd)
        expect(p.returncode == 2, f"belay {cmd[0]}: exit 2 (got {p.returncode})")
        expect(deep_json + ": nested deeper than 64" in p.stderr,
               f"belay {cmd[0]} names the file and the depth limit")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--belay", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case", choices=["interrupt", "sigterm", "time-limit", "reproducible", "hostile"])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    if a.case == "interrupt":
        case_interrupt(a)
    elif a.case == "sigterm":
        case_interrupt(a, signal.SIGTERM, 143)
    elif a.case == "time-limit":
        case_time_limit(a)
    elif a.case == "reproducible":
        case_reproducible(a)
    else:
        case_hostile(a)


if __name__ == "__main__":
    main()
