#!/usr/bin/env python3
"""Writes the B4 hanging-chain configs: the base (n = 5) and the n sweep as overlays.

The numbers follow the card in docs/benchmarks.md: p_i(0) = (i L, 0, 0), v_i(0) = 0,
p_e(0) = ((n+1) L, 0, 0), terminal p_e(T) = (0.6 (n+1) L, 0, 0). Run it again after
changing the card; the YAML files it writes are what the benchmarks use.
"""
L = 0.2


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
model: {{plugin: hanging_chain, options: {{n: 5, m: 0.1, D: 20.0, L: {L}, g: 9.81}}}}
horizon: {{intervals: 100, time: fixed, T: 4.0}}
controls:
  u: {{lower: -1, upper: 1}}
guess:
  controls: {{value: [0, 0, 0]}}
{terms(5)}transcription: {{plugin: multiple_shooting}}
integrator: {{plugin: rk4, options: {{substeps: 1}}}}
solver: {{plugin: ipopt, options: {{tol: 1.0e-8}}}}
"""
open("hanging_chain.yaml", "w").write(base)
for n in (1, 2, 4, 8, 16):
    open(f"hanging_chain_n{n}.yaml", "w").write(
        f"# B4 with n = {n} (nx = {6 * n + 3}); written by gen_hanging_chain.py.\nbase: hanging_chain.yaml\n"
        f"model: {{options: {{n: {n}}}}}\n{terms(n)}")
