#!/usr/bin/env python3
"""SymPy anchor: the same symbolic dynamics as `robosolve inertia --dynamics --json`, timed side by side.

For each bench case (a planar chain of R joints, symbols for l, dc, m, I; or a DH table of R joints with
symbolic parameters, CoMs and inertia tensors) SymPy derives
  M(q)   = sum_i m_i Jv_i^T Jv_i + I_i Jw_i^T Jw_i          (Jv_i the Jacobian of the CoM of link i;
           for a DH table Jw_i^T (0R_i Ic_i 0R_i^T) Jw_i)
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

Usage: bench/sympy_anchor.py [--robosolve build/robosolve] [--runs 20] [--sympy-runs 3] [--sympy-timeout 600] [CASE.json ...]
A SymPy derivation that passes --sympy-timeout seconds is stopped and reported as "> timeout".
Needs Debian's python3-sympy (only for this benchmark).
"""
import argparse
import json
import os
import resource
import signal
import subprocess
import sys
import re
import time

import sympy as sp
from sympy.core.cache import clear_cache
from sympy.simplify.fu import TR8

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_CASES = ["4r-absolute-symbolic.json", "8r-dh-symbolic.json"]


FUNCTIONS = {"sin", "cos", "tan", "sqrt", "exp", "log", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "abs"}


def expr(text):
    """A case expression: every other name a plain symbol (beta, gamma, E are no SymPy functions here)."""
    text = str(text).replace("^", "**")
    names = {n: sp.Symbol(n) for n in re.findall(r"[A-Za-z_]\w*", text) if n not in FUNCTIONS and n != "pi"}
    names["pi"], names["abs"] = sp.pi, sp.Abs
    return sp.parse_expr(text, local_dict=names)


def canonical(e):
    """The canonical trigonometric form: products of sines and cosines as sums of single ones."""
    return sp.expand(TR8(sp.expand(e)))


def christoffel_c(M, q, dq):
    """c_i = sum_jk 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) dq_j dq_k."""
    n = len(q)
    c = []
    for i in range(n):
        ci = 0
        for j in range(n):
            for k in range(n):
                ci += sp.Rational(1, 2) * (sp.diff(M[i, j], q[k]) + sp.diff(M[i, k], q[j])
                                           - sp.diff(M[j, k], q[i])) * dq[j] * dq[k]
        c.append(canonical(ci))
    return c


def sympy_dh_dynamics(case):
    """The standard DH chain: 0T_i by products (theta_i or d_i holds q_i, as the case writes it), Jv of the CoMs by
    differentiation, Jw's column j = z_{j-1} for a revolute joint j (0 for a prismatic one)."""
    rows = case["robot"]["dh"]
    n = len(rows)
    q = sp.symbols(f"q1:{n + 1}")
    dq = sp.symbols(f"dq1:{n + 1}")
    par = lambda r, k, d=0: expr(r.get(k, d))
    T = sp.eye(4)
    M = sp.zeros(n, n)
    zs, U = [], 0
    revolute = [r.get("type", "R").upper() == "R" for r in rows]
    grav = case["robot"].get("gravity")
    gv = sp.Matrix([par({"x": x}, "x") for x in grav]) if grav else None
    for i, r in enumerate(rows):
        zs.append(T[:3, 2])
        th, d, a, al = par(r, "theta"), par(r, "d"), par(r, "a"), par(r, "alpha")
        A = sp.Matrix([[sp.cos(th), -sp.sin(th) * sp.cos(al), sp.sin(th) * sp.sin(al), a * sp.cos(th)],
                       [sp.sin(th), sp.cos(th) * sp.cos(al), -sp.cos(th) * sp.sin(al), a * sp.sin(th)],
                       [0, sp.sin(al), sp.cos(al), d], [0, 0, 0, 1]])
        T = T * A
        com = sp.Matrix([par({"x": x}, "x") for x in r.get("com", [0, 0, 0])] + [1])
        pc = (T * com)[:3, 0]
        Jv = pc.jacobian(q)
        Jw = sp.zeros(3, n)
        for j in range(i + 1):
            if revolute[j]:
                Jw[:, j] = zs[j]
        I = r.get("inertia", 0)
        if isinstance(I, dict):  # a thin rod: m L^2/12 on the two transverse axes
            axis = "xyz".index(I["rod"])
            Ic = sp.diag(*[0 if k == axis else par(r, "m") * par(I, "length") ** 2 / 12 for k in range(3)])
        elif isinstance(I, list) and I and isinstance(I[0], list):
            Ic = sp.Matrix([[par({"x": x}, "x") for x in row] for row in I])
        elif isinstance(I, list):
            Ic = sp.diag(*[par({"x": x}, "x") for x in I])
        else:
            Ic = par({"x": I}, "x") * sp.eye(3)
        R = T[:3, :3]
        M += par(r, "m") * Jv.T * Jv + Jw.T * (R * Ic * R.T) * Jw
        if gv is not None:
            U -= par(r, "m") * (gv.T * pc)[0]
    M = M.applyfunc(canonical)
    c = christoffel_c(M, q, dq)
    g = [canonical(sp.diff(U, qi)) for qi in q] if gv is not None else [0] * n
    return M, c, g


class SympyTimeout(Exception):
    pass


def _alarm(signum, frame):
    raise SympyTimeout()


def sympy_dynamics(case):
    if "dh" in case["robot"]:
        return sympy_dh_dynamics(case)
    joints = case["robot"]["joints"]
    n = len(joints)
    absolute = case.get("coordinates", "dh") == "absolute"
    q = sp.symbols(f"q1:{n + 1}")
    dq = sp.symbols(f"dq1:{n + 1}")
    par = lambda j, k: expr(j.get(k, 0))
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
    c = christoffel_c(M, q, dq)
    grav = case["robot"].get("gravity")
    g = [0] * n
    if grav:
        gv = sp.Matrix([expr(x) for x in grav])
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
    ap.add_argument("--sympy-timeout", type=int, default=600)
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
        timed_out = False
        signal.signal(signal.SIGALRM, _alarm)
        for _ in range(a.sympy_runs):
            clear_cache()  # each run derives from scratch: SymPy remembers earlier results
            t = time.process_time()
            signal.alarm(a.sympy_timeout)
            try:
                sympy_dynamics(case)
            except SympyTimeout:
                timed_out = True
                break
            finally:
                signal.alarm(0)
            t_sympy = min(t_sympy, time.process_time() - t)
        floor, t_ginac, t_rs = spawn_seconds([["/bin/true"], ginac, [a.robosolve, "inertia", "--dynamics", "--json", path]],
                                             a.runs)
        ginac_ratio = f"{t_ginac / floor:12.1f}" if ginac[0] != "/bin/true" else f"{'-':>12}"
        if timed_out:
            sym, ratio = f"> {a.sympy_timeout}s".rjust(10), f"> {a.sympy_timeout / t_rs:.0f}".rjust(16)
        else:
            sym, ratio = f"{t_sympy * 1e3:8.0f}ms", f"{t_sympy / t_rs:16.0f}"
        print(f"{os.path.basename(path):<28} {sym} {t_rs * 1e3:8.1f}ms {floor * 1e3:8.1f}ms"
              f" {ratio} {t_rs / floor:16.1f} {ginac_ratio}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
