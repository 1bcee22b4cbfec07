#!/usr/bin/env python3
"""The DH robot's M, c, g from robosolve against SymPy doing the same derivation independently (0T_i by
4 x 4 products, Jv by differentiation, Jw from the z axes, M = sum m Jv^T Jv + Jw^T R I R^T Jw, c by
Christoffel symbols, g = dU/dq: bench/sympy_anchor.py). Every bundled DH inertia case and random DH robots
(R and P joints, twists among 0, +-pi/2, pi/3 and a symbolic beta, full inertia tensors, symbolic lengths and
masses) are compared at random values of every symbol, to relative 1e-9.

  dh_sympy_test.py ROBOSOLVE CASES_DIR [--count N] [--seed S]

The last line is "N passed, M failed"; exit 0 when M = 0, 1 otherwise, 77 when SymPy is missing.
"""
import argparse
import glob
import json
import os
import random
import subprocess
import sys
import tempfile

try:
    import sympy as sp
except ImportError:
    print("python3-sympy is missing: skipped")
    sys.exit(77)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "bench"))
import sympy_anchor  # noqa: E402


parse = sympy_anchor.expr


def random_robot(rng, n):
    twists = ["0", "pi/2", "-pi/2", "pi/3", "beta"]
    rows = []
    for i in range(1, n + 1):
        prismatic = rng.random() < 0.3
        k = str(i)
        I = [["I%sxx" % k, "I%sxy" % k, "I%sxz" % k], ["I%sxy" % k, "I%syy" % k, "I%syz" % k],
             ["I%sxz" % k, "I%syz" % k, "I%szz" % k]]
        row = {"type": "P" if prismatic else "R", "alpha": rng.choice(twists), "a": rng.choice(["0", "a" + k]),
               "d": ("q%s + d%s" % (k, k)) if prismatic else rng.choice(["0", "d" + k]),
               "theta": rng.choice(["0", "pi/2"]) if prismatic else rng.choice(["q" + k, "q%s + pi/2" % k]),
               "m": "m" + k, "com": ["x" + k, rng.choice(["0", "y" + k]), "z" + k], "inertia": I}
        rows.append(row)
    return {"problem": "inertia", "robot": {"dh": rows, "gravity": rng.choice([[0, 0, "-g0"], [0, "-g0", 0]])}}


def robosolve_model(exe, case):
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(case, f)
        path = f.name
    try:
        out = subprocess.run([exe, "inertia", "--dynamics", "--json", path], capture_output=True, text=True, timeout=300)
    finally:
        os.unlink(path)
    if out.returncode != 0:
        raise RuntimeError(out.stderr.strip())
    s = json.loads(out.stdout)["symbolic"]
    return sp.Matrix([[parse(e) for e in row] for row in s["M"]]), [parse(e) for e in s["c"]], \
        [parse(e) for e in s.get("g", ["0"] * len(s["c"]))]


def agree(a, b, at):
    x, y = complex(sp.sympify(a).subs(at).evalf(30)), complex(sp.sympify(b).subs(at).evalf(30))
    return abs(x - y) <= 1e-9 * max(1.0, abs(x), abs(y))


def compare(exe, case, rng, label):
    M, c, g = robosolve_model(exe, case)
    Ms, cs, gs = sympy_anchor.sympy_dynamics(case)
    names = set()
    for e in list(M) + c + g + list(Ms) + list(cs) + list(gs):
        names |= {s.name for s in sp.sympify(e).free_symbols}
    for trial in range(3):
        at = {sp.Symbol(nm): sp.Rational(rng.randint(-150, 150), 100) for nm in sorted(names)}
        for i in range(M.rows):
            for j in range(M.cols):
                if not agree(M[i, j], Ms[i, j], at):
                    return f"{label}: M[{i}][{j}] differs at {at}"
            if not agree(c[i], cs[i], at):
                return f"{label}: c[{i}] differs at {at}"
            if not agree(g[i], gs[i], at):
                return f"{label}: g[{i}] differs at {at}"
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robosolve")
    ap.add_argument("cases")
    ap.add_argument("--count", type=int, default=12)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    work = []
    for path in sorted(glob.glob(os.path.join(a.cases, "**", "*.json"), recursive=True)):
        case = json.load(open(path))
        if case.get("problem") == "inertia" and "dh" in case.get("robot", {}):
            case = {"problem": "inertia", "robot": case["robot"]}  # the symbolic model (values and state dropped)
            work.append((os.path.relpath(path, a.cases), case))
    for k in range(a.count):
        work.append((f"random robot {k + 1}", random_robot(rng, 1 + k % 3)))
    passed = failed = 0
    for label, case in work:
        try:
            why = compare(a.robosolve, case, rng, label)
        except Exception as e:  # noqa: BLE001 - any failure of either side is a failed comparison
            why = f"{label}: {e}"
        if why:
            failed += 1
            print("FAIL", why)
        else:
            passed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
