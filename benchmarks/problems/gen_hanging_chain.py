#!/usr/bin/env python3
"""Writes the B4 hanging-chain configs: the base (n = 5) and the n sweep as overlays.

The numbers follow the card (docs/benchmark_problems.md, B4): p_i(0) = (i L, 0, 0),
v_i(0) = 0, p_e(0) = ((n+1) L, 0, 0), terminal p_e(T) = (0.6 (n+1) L, 0, 0). Run it again after
changing the card; the YAML files it writes are what the benchmarks use.

The initial guess is NOT the card's (every node at x(0), u = 0); dynamics, cost, constraints and
bounds are the card's. Every node is guessed at the static equilibrium of the chain hanging
between p_0 = 0 and the final p_e, with a small bump out of the x-z plane, u = 0:

- x(0) (a straight chain at zero tension) is a singular point of the dynamics: the links have
  no transverse stiffness there, so Ipopt's first Newton steps are huge (||d|| ~ 80 for n = 8),
  need large Hessian regularization and are cut to alpha ~ 1e-4 by the line search.
- Any guess with every p_i[1] = 0 keeps all iterates in the plane y = 0 (the problem is
  symmetric in y, so every y-gradient stays exactly 0), and the planar KKT point is a saddle for
  n >= 8: Ipopt then needs Hessian regularization at every iteration, converges only linearly and
  stops at Solved_To_Acceptable_Level (n = 8: objective 49.986 in 104-208 iterations). The bump
  (BUMP sin(pi i / (n+1)) along y) breaks the symmetry; Ipopt then finds the out-of-plane
  minimum (n = 8: objective 49.927, Solve_Succeeded).
"""
import math

M, D, L, G = 0.1, 20.0, 0.2, 9.81
BUMP = 0.05  # [m], out-of-plane amplitude of the guess


def hanging(n, span):
    """The static equilibrium of the n masses between p_0 = 0 and p_e = (span, 0, 0) in the x-z
    plane: with both ends at z = 0 it is symmetric, so the link forces are f_k = (H, 0, V_1 +
    (k - 1) m g) with V_1 = -n m g / 2, each link stretched to |d_k| = L + |f_k| / D; H is found by
    bisection on the span (which grows with H). Returns p_0 .. p_{n+1} as (x, z)."""

    def shape(H):
        pts = [(0.0, 0.0)]
        for k in range(1, n + 2):
            fx, fz = H, -n * M * G / 2 + (k - 1) * M * G
            f = math.hypot(fx, fz)
            d = L + f / D
            x, z = pts[-1]
            pts.append((x + fx / f * d, z + fz / f * d))
        return pts

    lo, hi = 1e-9, 1e4
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if shape(mid)[-1][0] < span:
            lo = mid
        else:
            hi = mid
    return shape(0.5 * (lo + hi))


def r(v):
    return round(v, 12) + 0.0  # + 0.0: no "-0.0"


def guess(n):
    pts = hanging(n, 0.6 * (n + 1) * L)
    x = []
    for i in range(1, n + 1):
        x += [r(pts[i][0]), r(BUMP * math.sin(math.pi * i / (n + 1))), r(pts[i][1])]
    x += [0] * (3 * n)
    x += [r(0.6 * (n + 1) * L), 0, 0]
    return f"""guess:                          # not the card's: see gen_hanging_chain.py
  states: {{from: {x}}}
  controls: {{value: [0, 0, 0]}}
"""


def terms(n):
    x0 = []
    for i in range(1, n + 1):
        x0 += [round(i * L, 12), 0, 0]
    x0 += [0] * (3 * n)
    x0 += [round((n + 1) * L, 12), 0, 0]
    vs = ", ".join(f"v{i}" for i in range(1, n + 1))
    pe_T = round(0.6 * (n + 1) * L, 12)
    return f"""terms:
  - plugin: initial_state
    options: {{values: {x0}}}
  - plugin: final_state
    options: {{variables: [pe], values: [{pe_T}, 0, 0]}}
  - plugin: regularization      # sum_k h |v|^2 at nodes 0..N-1
    options: {{variables: [{vs}], weight: 1.0, scale_by_dt: true, at: intervals}}
  - plugin: regularization      # sum_k h 0.1 |u|^2
    options: {{variables: [u], weight: 0.1, scale_by_dt: true, at: intervals}}
  - plugin: regularization      # 10 |v(T)|^2
    options: {{variables: [{vs}], weight: 10.0, at: final}}
"""


base = f"""# B4 Hanging chain of n = 5 masses (nx = 6n + 3 = 33); written by gen_hanging_chain.py.
# The n sweep: hanging_chain_n1.yaml ... hanging_chain_n16.yaml are overlays of this file.
model: {{plugin: hanging_chain, options: {{n: 5, m: {M}, D: {D}, L: {L}, g: {G}}}}}
horizon: {{intervals: 100, time: fixed, T: 4.0}}
controls:
  u: {{lower: -1, upper: 1}}
{guess(5)}{terms(5)}transcription: {{plugin: multiple_shooting}}
integrator: {{plugin: rk4, options: {{substeps: 1}}}}
solver: {{plugin: ipopt, options: {{tol: 1.0e-8}}}}
"""
open("hanging_chain.yaml", "w").write(base)
for n in (1, 2, 4, 8, 16):
    open(f"hanging_chain_n{n}.yaml", "w").write(
        f"# B4 with n = {n} (nx = {6 * n + 3}); written by gen_hanging_chain.py.\nbase: hanging_chain.yaml\n"
        f"model: {{options: {{n: {n}}}}}\n{guess(n)}{terms(n)}")
