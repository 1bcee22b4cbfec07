#!/usr/bin/env python3
"""SymPy anchor: the same symbolic dynamics as `robosolve inertia --dynamics --json`, timed side by side.

For each bench case (a planar chain of R joints, symbols for l, dc, m, I) SymPy derives
  M(q)   = sum_i m_i Jv_i^T Jv_i + I_i Jw_i^T Jw_i          (Jv_i the Jacobian of the CoM of link i)
  c_i    = sum_jk 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) dq_j dq_k   (Christoffel symbols)
  g(q)   = dU/dq,  U = -sum_i m_i g^T p_ci
each entry brought to a canonical trigonometric form by its fastest route (expand, TR8 product-to-sum,
expand, collect), which is what robosolve prints. The ratios printed are, measured in the same run as CPU time (user + system):
  SymPy / robosolve   (the derivation in SymPy, import excluded, against the whole robosolve command)
  robosolve / floor   (the whole command against the process floor /bin/true, both spawned the same way)
  GiNaC / floor       (bench/ginac_floor.cpp: a program that only starts GiNaC, linked as robosolve is; no
                       robosolve command can cost less, so this is the lowest robosolve / floor can reach)
Each time is the fastest of its runs (--sympy-runs for SymPy, --runs for the commands), taken in turns: on a
shared machine the other load only ever adds time, so the minimum is the steadiest estimate of the cost.

Usage: bench/sympy_anchor.py [--robosolve build/robosolve] [--runs 20] [--sympy-runs 3] [CASE.json ...]
Needs Debian's python3-sympy (only for this benchmark).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time

import sympy as sp
from sympy.core.cache import clear_cache
from sympy.simplify.fu import TR8

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_CASES = ["4r-absolute-symbolic.json", "8r-dh-symbolic.json"]


def canonical(e):
    """The canonical trigonometric form: products of sines and cosines as sums of single ones."""
    return sp.expand(TR8(sp.expand(e)))


def sympy_dynamics(case):
    joints = case["robot"]["joints"]
    n = len(joints)
    absolute = case.get("coordinates", "dh") == "absolute"
    q = sp.symbols(f"q1:{n + 1}")
    dq = sp.symbols(f"dq1:{n + 1}")
    par = lambda j, k: sp.sympify(str(j.get(k, 0)))
    phi, p, Ms = [], sp.Matrix([0, 0]), sp.zeros(n, n)
    angle = 0
    for i, j in enumerate(joints):
        angle = q[i] if absolute else angle + q[i]
        phi.append(angle)
        u = sp.Matrix([sp.cos(angle), sp.sin(angle)])
        pc = p + par(j, "dc") * u
        Jv = pc.jacobian(q)
        Jw = sp.Matrix([[sp.diff(angle, qk) for qk in q]])
        Ms += par(j, "m") * Jv.T * Jv + par(j, "I") * Jw.T * Jw
        p = p + par(j, "l") * u
    M = Ms.applyfunc(canonical)
    c = []
    for i in range(n):
        ci = 0
        for j in range(n):
            for k in range(n):
                ci += sp.Rational(1, 2) * (sp.diff(M[i, j], q[k]) + sp.diff(M[i, k], q[j])
                                           - sp.diff(M[j, k], q[i])) * dq[j] * dq[k]
        c.append(canonical(ci))
    grav = case["robot"].get("gravity")
    g = [0] * n
    if grav:
        gv = sp.Matrix([sp.sympify(str(x)) for x in grav])
        U, p, angle = 0, sp.Matrix([0, 0]), 0
        for i, j in enumerate(joints):
            angle = q[i] if absolute else angle + q[i]
            u = sp.Matrix([sp.cos(angle), sp.sin(angle)])
            U -= par(j, "m") * (gv.T * (p + par(j, "dc") * u))[0]
            p = p + par(j, "l") * u
        g = [canonical(sp.diff(U, qi)) for qi in q]
    return M, c, g


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def spawn_seconds(cmds, runs):
    """Fastest CPU time (user + system) of each command (output discarded) over `runs` rounds, the commands
    run in turns after one warm-up run each. CPU time rather than wall time: on a shared machine it depends
    far less on the other load."""
    for cmd in cmds:
        subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
    times = [[] for _ in cmds]
    for _ in range(runs):
        for k, cmd in enumerate(cmds):
            t = children_cpu()
            subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
            times[k].append(children_cpu() - t)
    return [min(t) for t in times]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robosolve", default=os.path.join(HERE, "..", "build", "robosolve"))
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--sympy-runs", type=int, default=3)
    ap.add_argument("--ginac-floor", default=os.path.join(HERE, "..", "build", "bench", "robosolve_ginac_floor"))
    ap.add_argument("cases", nargs="*")
    a = ap.parse_args()
    cases = a.cases or [os.path.join(HERE, "cases", c) for c in DEFAULT_CASES]
    ginac = [a.ginac_floor] if os.path.exists(a.ginac_floor) else ["/bin/true"]  # not built: no column
    print(f"{'case':<28} {'SymPy':>9} {'robosolve':>10} {'/bin/true':>10} {'SymPy/robosolve':>16} {'robosolve/floor':>16}"
          f" {'GiNaC/floor':>12}")
    for path in cases:
        case = json.load(open(path))
        t_sympy = float("inf")
        for _ in range(a.sympy_runs):
            clear_cache()  # each run derives from scratch: SymPy remembers earlier results
            t = time.process_time()
            sympy_dynamics(case)
            t_sympy = min(t_sympy, time.process_time() - t)
        floor, t_ginac, t_rs = spawn_seconds([["/bin/true"], ginac, [a.robosolve, "inertia", "--dynamics", "--json", path]],
                                             a.runs)
        ginac_ratio = f"{t_ginac / floor:12.1f}" if ginac[0] != "/bin/true" else f"{'-':>12}"
        print(f"{os.path.basename(path):<28} {t_sympy * 1e3:8.0f}ms {t_rs * 1e3:8.1f}ms {floor * 1e3:8.1f}ms"
              f" {t_sympy / t_rs:16.0f} {t_rs / floor:16.1f} {ginac_ratio}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
