#!/usr/bin/env python3
"""Every string under "symbolic" in the JSON output of every bundled case is an expression SymPy reads.

usage: symbolic_strings_test.py ROBOSOLVE REPO_ROOT

Each string is read as the README says a script reads it:
parse_expr(s, local_dict={n: Symbol(n) for n in out["symbols"]}). The "rel" of a relation object
{"lhs", "rel", "rhs"} is the one string that is not an expression. Words belong under "descriptions".
Also, as a check that the test can fail: a string of words is refused by the same reading.
Exits 77 (ctest's SKIP_RETURN_CODE) when SymPy is missing.
"""
import glob
import json
import subprocess
import sys

try:
    from sympy import Symbol
    from sympy.parsing.sympy_parser import parse_expr
except ImportError:
    print("SKIP: the python3 sympy module is missing (Debian: apt-get install python3-sympy)")
    sys.exit(77)

robosolve, root = sys.argv[1], sys.argv[2]


def reads(text, names):
    try:
        parse_expr(text, local_dict={n: Symbol(n) for n in names})
        return True
    except Exception:
        return False


assert not reads("the y coordinate of the tip of link 2", []), "the test could not fail"

bad, total = [], 0
for case in sorted(glob.glob(f"{root}/cases/*/*.json")):
    run = subprocess.run([robosolve, "solve", "--json", case], capture_output=True, text=True, timeout=600)
    if run.returncode != 0:
        bad.append(f"{case}: exit {run.returncode}: {run.stderr.strip()}")
        continue
    out = json.loads(run.stdout)
    for doc in out if isinstance(out, list) else [out]:
        names = doc.get("symbols", [])

        def walk(x, path):
            global total
            if isinstance(x, dict):
                for k, v in x.items():
                    if k != "rel":
                        walk(v, f"{path}.{k}")
            elif isinstance(x, list):
                for i, v in enumerate(x):
                    walk(v, f"{path}[{i}]")
            elif isinstance(x, str):
                total += 1
                if not reads(x, names):
                    bad.append(f"{case}: {path} = {x!r}")

        walk(doc["symbolic"], "symbolic")

for b in bad[:40]:
    print("FAIL", b)
print(f"{total} symbolic strings of {len(glob.glob(f'{root}/cases/*/*.json'))} bundled cases, {len(bad)} not read by SymPy")
sys.exit(1 if bad else 0)
