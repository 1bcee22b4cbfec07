#!/usr/bin/env python3
"""Every name robosolve's reader takes as a symbol reads back exactly through SymPy's parse_expr with the
result's "symbols" list (README: parse_expr(s, local_dict={n: Symbol(n) for n in out["symbols"]})), and every
name that would not is refused.

  reader_names_test.py READ_EXPRESSIONS

The names tried: every name of SymPy's default namespace, Python's builtins and keywords, and exam names. Each is
used in an expression with the grammar's functions, a float, a fraction and pi, printed by robosolve as its JSON
output prints it, read back by parse_expr, and compared with SymPy's own reading of the text.
"""
import builtins
import keyword
import subprocess
import sys

try:
    import sympy
    from sympy.parsing.sympy_parser import convert_xor, parse_expr, rationalize, standard_transformations
except ImportError:
    print("python3-sympy is missing: skipped")
    sys.exit(77)

TEMPLATE = ("2*{n}^2 + {n}*x - 3/2*{n}^-1 + 0.25*abs(x)*sign(x)*atan2(x, {n}) + exp(x)*log(x)*asin(x)*tanh(x) "
            "+ pi*sqrt(2)*cos({n} - x)")
EXAM = ["I", "S", "N", "O", "Q", "beta", "gamma", "zeta", "max", "min", "len", "eval", "open", "print", "source",
        "Pi_", "Ic1", "mp", "g0", "Symbol_"]
# Names the reader refuses although parse_expr with the list would read them back: the grammar's own words
# (its functions; pi, which is the constant; e and E, Euler's number for plain sympify) and the classes
# parse_expr's transformations call. The test fails if any of them is accepted as a symbol.
FUNCTIONS = ["sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh",
             "atanh", "exp", "log", "abs", "sign", "Max"]
REFUSED_ANYWAY = {"Rational", "Symbol", "Function", "Pi", "E", "e"} | set(FUNCTIONS)


def main():
    tool = sys.argv[1]
    ns = {}
    exec("from sympy import *", ns)
    # pi is the constant in both readings (not a symbol to try); x is the template's other symbol
    names = sorted({n for n in list(ns) + dir(builtins) + keyword.kwlist + EXAM + FUNCTIONS
                    if n.isidentifier() and n not in ("x", "pi")})
    texts = [TEMPLATE.format(n=n) for n in names]
    run = subprocess.run([tool, "--sympy"], input="\n".join(texts) + "\n", capture_output=True, text=True,
                         timeout=600)
    answers = run.stdout.split("\n")[:-1]
    if run.returncode != 0 or len(answers) != len(texts):
        print(f"read_expressions failed ({run.returncode}): {run.stderr}")
        return 1
    failed, accepted, refused = [], 0, 0
    x = sympy.Symbol("x")
    for n, text, answer in zip(names, texts, answers):
        verdict, _, detail = answer.partition(" ")
        N = sympy.Symbol(n)
        # what the text means: SymPy reads it with n a symbol (the reference the printed string must equal)
        try:
            want = parse_expr(text, local_dict={n: N, "x": x},
                              transformations=standard_transformations + (convert_xor, rationalize))
            want_ok = (want - (2*N**2 + N*x - sympy.Rational(3, 2)/N + sympy.Rational(1, 4)*sympy.Abs(x)*sympy.sign(x)
                               * sympy.atan2(x, N) + sympy.exp(x)*sympy.log(x)*sympy.asin(x)*sympy.tanh(x)
                               + sympy.pi*sympy.sqrt(2)*sympy.cos(N - x))).equals(0)
        except Exception:
            want_ok = False
        if verdict == "error":
            refused += 1
            if want_ok and n not in REFUSED_ANYWAY:
                failed.append(f"{n}: refused, but parse_expr reads it back: {detail}")
            continue
        accepted += 1
        symbols, _, printed = detail.partition("|")
        try:
            got = parse_expr(printed, local_dict={s: sympy.Symbol(s) for s in symbols.split(",") if s})
            same = want_ok and (got - want).equals(0)
        except Exception as err:
            same = False
            printed += f"  ({type(err).__name__}: {err})"
        if not same:
            failed.append(f"{n}: accepted, but its JSON string {printed!r} does not read back as {text!r}")
        if n in REFUSED_ANYWAY:
            failed.append(f"{n}: accepted as a symbol")
    for f in failed:
        print("FAIL", f)
    print(f"{len(names)} names: {accepted} accepted as symbols (each reads back), {refused} refused")
    print(f"{len(names) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
