#!/usr/bin/env python3
"""The expression reader against Python and SymPy: random expressions written in Python's grammar are read by
robosolve (the test tool read_expressions), by SymPy's parse_expr and by Python's own parser (ast), evaluated at
the same random values (robosolve: GiNaC; Python's tree: mpmath at 30 digits, node by node, in the reals as
Python's math module: a negative number to a power that is no integer, asin(2), acosh(-40) are refused), and must
agree.

  reader_sympy_test.py READ_EXPRESSIONS [--count N] [--seed S] [--jobs J] [--gate full|tokens]

Every expression: unary signs after every operator and at every depth, ^ and ** chains, nested parentheses, the
grammar's functions, decimals with exponents, with and without spaces; a fifth of them mutated (a character
inserted, deleted or doubled) so that many are not expressions at all. Decimals are exact on both sides. Verdicts:
  - both give a finite real number: equal to relative 1e-10 (absolute floor 1e-9 for cancellation);
  - Python's value depends on its precision (30 and 50 digits differ: 8/sin(pi), an exact zero the reference
    rounds): no verdict (skipped);
  - SymPy refuses the text, or Python's value is not a finite real number (1/0, 0**-1, log(0), not real):
    robosolve gives an error, unless robosolve's value is the one both CASes get when they simplify as they read
    (1**(1/0) = 1, x**0 = 1, 0*x = 0: SymPy's reading, or Python's evaluation with those rules);
  - robosolve's reader refuses what both read: only the forms the grammar treats otherwise on purpose (KNOWN);
  - robosolve's numeric evaluation refuses a value Python finds real (a float range exceeded, a value whose digits
    depend on the precision): an error, never a wrong number, tolerated in at most 1 in 200;
  - robosolve's evaluation takes longer than 5 s: tolerated in at most 1 in 1,000.
The last line is "N passed, M failed"; exit 0 when M = 0, 1 otherwise, 77 when SymPy is missing.
"""
import argparse
import multiprocessing
import os
import ast
import random
import resource
import select
import signal
import subprocess
import sys
from fractions import Fraction

try:
    import mpmath
    import sympy
    from sympy.parsing.sympy_parser import (convert_xor, parse_expr, rationalize,
                                            standard_transformations, stringify_expr)
except ImportError:
    print("python3-sympy is missing: skipped")
    sys.exit(77)

TRANSFORMATIONS = standard_transformations + (convert_xor, rationalize)

# Symbols, exam names among them (I, S, beta, gamma, ... are plain symbols for robosolve and for parse_expr with
# a local_dict, as the README says).
SYMBOLS = ["a", "b", "c", "x", "m1", "l2", "I", "S", "beta", "gamma", "zeta", "N", "Q", "O", "max", "len"]
FUNCTIONS1 = ["sin", "cos", "tan", "exp", "log", "sqrt", "abs", "sign", "atan", "asin", "acos", "sinh", "cosh",
              "tanh", "asinh", "acosh", "atanh"]

# robosolve's refusals of text that SymPy reads, on purpose (README, "The expression grammar"): a message
# fragment each.
KNOWN = [
    "0^0 is not defined",                    # SymPy: 1; GiNaC refuses it
    "(floor division) is not supported",     # a//b
    "unexpected '%'",                        # a % b (Mod for SymPy)
    "exponents larger than 64",              # a symbolic base to a large power
    "too large to compute exactly",          # an exact number of more than 10,000 digits
    "is not a real expression",              # a constant that is not real (atanh(2)) where Python's total
                                             # value has a negligible imaginary part
    "atan2(0, 0) is not defined",            # SymPy: nan, GiNaC: 0 (also at the values)
    "depends on the floating-point precision",  # at the values: sin of 1e20, which CLN gets wrong
]


def simplified_value(text, values):
    """SymPy's value of the text as SymPy evaluates while reading (1**x = 1, 0*x = 0, as GiNaC does): the reading
    that both CASes give where Python's strict evaluation meets an undefined part that they simplify away."""
    local = {n: sympy.Symbol(n) for n in SYMBOLS}
    signal.alarm(5)
    try:
        e = parse_expr(text, local_dict=local, transformations=TRANSFORMATIONS)
        v = sympy.N(e.xreplace({local[n]: q for n, q in values.items()}), 30)
        return float(v) if v.is_real and v.is_finite else None
    except Exception:
        return None
    finally:
        signal.alarm(0)


class Generator:
    def __init__(self, rng):
        self.r = rng

    def space(self):
        return " " if self.r.random() < 0.3 else ""

    def number(self, small=False):
        r = self.r
        if small:
            return str(r.randint(0, 3))
        k = r.random()
        if k < 0.45:
            return str(r.randint(0, 40))
        if k < 0.6:
            return f"{r.randint(0, 9)}.{r.randint(0, 99):02d}"
        if k < 0.7:
            return f".{r.randint(1, 99)}"
        if k < 0.78:
            return f"{r.randint(1, 9)}."
        if k < 0.9:
            return f"{r.randint(1, 9)}{r.choice('eE')}{r.choice(['', '+', '-'])}{r.randint(0, 3)}"
        return f"{r.randint(1, 9)}.{r.randint(0, 9)}e-{r.randint(1, 3)}"

    def signs(self):
        r = self.r
        k = r.random()
        if k < 0.55:
            return ""
        n = 1 if k < 0.85 else r.randint(2, 4)
        return "".join(r.choice("+-") + self.space() for _ in range(n))

    def atom(self, depth, small=False):
        r = self.r
        k = r.random()
        if depth <= 0 or k < 0.35:
            return self.number(small) if r.random() < 0.45 else r.choice(SYMBOLS if not small else SYMBOLS[:4])
        if k < 0.5:
            return "pi" if r.random() < 0.3 else "(" + self.space() + self.sum(depth - 1, small) + self.space() + ")"
        if k < 0.9:
            f = r.choice(FUNCTIONS1)
            sep = " " if r.random() < 0.05 else ""  # sin (x) is a call, as in Python
            return f + sep + "(" + self.sum(depth - 1, small) + ")"
        return "atan2(" + self.sum(depth - 1, small) + "," + self.space() + self.sum(depth - 1, small) + ")"

    def power(self, depth, small=False):
        r = self.r
        out = self.atom(depth, small)
        if r.random() < 0.3:
            for _ in range(r.choice([1, 1, 1, 2, 2, 3])):  # chains: right-associative
                op = r.choice(["^", "**"])
                out += self.space() + op + self.space() + self.signs() + self.atom(min(depth, 1), small=True)
        return out

    def unary(self, depth, small=False):
        return self.signs() + self.power(depth, small)

    def term(self, depth, small=False):
        out = self.unary(depth, small)
        for _ in range(self.r.choice([0, 0, 1, 1, 2])):
            out += self.space() + self.r.choice("*/") + self.space() + self.unary(depth, small)
        return out

    def sum(self, depth, small=False):
        out = self.term(depth, small)
        for _ in range(self.r.choice([0, 1, 1, 2])):
            out += self.space() + self.r.choice("+-") + self.space() + self.term(depth, small)
        return out

    def expression(self):
        text = self.sum(self.r.choice([0, 1, 1, 2, 2, 3]))
        if self.r.random() < 0.2:
            text = self.mutate(text)
        return text

    def mutate(self, text):
        r = self.r
        i = r.randrange(len(text) + 1)
        k = r.random()
        if k < 0.4 or not text:
            return text[:i] + r.choice("+-*/^()., 2ea%") + text[i:]
        if k < 0.7:
            return text[:i] + text[i + 1:]
        return text[:i] + text[i:i + 1] * 2 + text[i + 1:]


class Timeout(Exception):
    pass


def on_alarm(signum, frame):
    raise Timeout()


def real_only(f):
    def g(*args):
        if any(mpmath.im(mpmath.mpmathify(x)) != 0 for x in args):
            raise ValueError(f"{f.__name__} of a complex number")
        return f(*args)
    return g


def log(z):
    if z == 0:
        raise ValueError("log(0)")
    return mpmath.log(z)


def finite(f):
    """f, refusing an infinite result (mpmath's atanh(1) = inf, where GiNaC and SymPy see a pole)."""
    def g(*args):
        v = f(*args)
        if not mpmath.isfinite(v):
            raise ValueError(f"{getattr(f, '__name__', 'f')} has a pole there")
        return v
    return g


def in_the_reals(name, f):
    """f of real numbers, refusing a value that is not real (asin(2), acosh(-40), log(-1)): robosolve computes in
    the reals, as Python's math module does, also inside an expression (README, "The expression grammar")."""
    def g(*args):
        v = f(*args)
        if mpmath.im(mpmath.mpmathify(v)) != 0:
            raise ValueError(f"{name} of this argument is not real")
        return v
    g.__name__ = name
    return g


# The grammar's functions for Python's own evaluation, in the reals as Python's math module.
PY_FUNCTIONS = {
    "sin": mpmath.sin, "cos": mpmath.cos, "tan": mpmath.tan, "asin": mpmath.asin, "acos": mpmath.acos,
    "atan": mpmath.atan, "atan2": real_only(mpmath.atan2), "sinh": mpmath.sinh, "cosh": mpmath.cosh,
    "tanh": mpmath.tanh, "asinh": mpmath.asinh, "acosh": mpmath.acosh, "atanh": mpmath.atanh, "exp": mpmath.exp,
    "log": log, "sqrt": mpmath.sqrt, "abs": abs, "sign": real_only(mpmath.sign),
}
PY_FUNCTIONS = {name: finite(in_the_reals(name, f)) for name, f in PY_FUNCTIONS.items()}


def py_power(b, x):
    """b**x of real numbers as Python's math.pow: 0**0 = 1, 0**negative and a negative base to a power that is not
    an integer raise."""
    if b == 0:
        if x == 0:
            return mpmath.mpf(1)
        if x < 0:
            raise ZeroDivisionError("0 to a negative power")
        return mpmath.mpf(0)
    # isint, not int(): int() of an exponent of 10^(10^8) builds a Python integer of 10^8 digits
    if b > 0 or mpmath.isint(x):
        return mpmath.power(b, x)
    # an exact integer that 30 digits round (a^-x^3 = -6561 at a = 1/3, x = -2): robosolve's exact one is right
    if abs(x) < mpmath.mpf(10) ** 20 and abs(x - mpmath.nint(x)) <= mpmath.mpf(10) ** -24 * max(1, abs(x)):
        return mpmath.power(b, mpmath.nint(x))
    raise ValueError("a negative number to a power that is not an integer is not real")  # math.pow's refusal


def py_value(node, text, at, lenient=False):
    """The value of the tree Python's own parser (ast) gives the text, evaluated node by node in mpmath: numbers
    from their literal text (decimals exact to 30 digits), symbols at their values, the grammar's functions.
    lenient: with the rules both CASes apply as they read, whatever the other operand is (x^0 = 1, 1^x = 1,
    0*x = 0): the value robosolve and SymPy give where the strict value meets an undefined part they drop."""
    if isinstance(node, ast.Expression):
        return py_value(node.body, text, at, lenient)
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        literal = ast.get_source_segment(text, node)
        return mpmath.mpf("0" + literal if literal.startswith(".") else literal)  # mpmath cannot read ".0"
    if isinstance(node, ast.Name):
        if node.id == "pi":
            return +mpmath.pi
        if node.id in at:
            return at[node.id]
        raise NameError(node.id)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
        v = py_value(node.operand, text, at, lenient)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp):
        if lenient and isinstance(node.op, (ast.Mult, ast.Pow)):
            sides = []
            for side in (node.left, node.right):
                try:
                    sides.append(py_value(side, text, at, True))
                except (ZeroDivisionError, ValueError, OverflowError, TypeError, NameError):
                    sides.append(None)
            l, r = sides
            if isinstance(node.op, ast.Mult) and (l == 0 or r == 0) and (l is None or r is None):
                return mpmath.mpf(0)
            if isinstance(node.op, ast.Pow) and (r == 0 or l == 1) and (l is None or r is None):
                return mpmath.mpf(1)
            if l is None or r is None:
                raise ValueError("undefined")
        else:
            l, r = py_value(node.left, text, at, lenient), py_value(node.right, text, at, lenient)
        if isinstance(node.op, ast.Add):
            return l + r
        if isinstance(node.op, ast.Sub):
            return l - r
        if isinstance(node.op, ast.Mult):
            return l * r
        if isinstance(node.op, ast.Div):
            if r == 0:
                raise ZeroDivisionError("division by zero")
            return l / r
        if isinstance(node.op, ast.Pow):
            return py_power(l, r)
        raise ValueError(f"operator {type(node.op).__name__} (not in the grammar: refused by robosolve)")
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in PY_FUNCTIONS \
            and not node.keywords:
        return PY_FUNCTIONS[node.func.id](*[py_value(a, text, at, lenient) for a in node.args])
    raise ValueError(f"{type(node).__name__} is no expression of the grammar")


def tree_value(tree, python, values, digits, lenient=False):
    """The value of Python's tree at `digits` digits, real (py_value refuses what leaves the reals)."""
    with mpmath.workdps(digits):
        v = mpmath.mpmathify(py_value(tree, python, {n: mpmath.mpf(q.p) / q.q for n, q in values.items()}, lenient))
        return +mpmath.re(v)


def lenient_value(tree, python, values):
    """The tree's value with the rules both CASes apply as they read (x^0 = 1, 1^x = 1, 0*x = 0), or None."""
    try:
        v = tree_value(tree, python, values, 30, lenient=True)
        return float(v) if mpmath.isfinite(v) else None
    except Exception:
        return None


SYMPY_GLOBALS = {}
exec("from sympy import *", SYMPY_GLOBALS)  # what parse_expr's code sees


def sympy_value(text, values, gate="full"):
    """("ok", value, |value|) | ("refused", why) | ("skip", why): whether SymPy's parse_expr reads the text, and
    its value as Python itself reads it (CPython's parser; numbers, symbols and functions in mpmath at 30 digits;
    principal branches). SymPy's evaluation is not used for the value: it rewrites as it reads (1**(1/0) = 1).
    gate "full": parse_expr as a user calls it; "tokens": parse_expr's own first step alone (SymPy's tokenizer and
    the same transformations, stringify_expr) and Python's compiler on the code it writes, without building SymPy's
    objects - a hundred times faster, for long runs (docs/robustness.md: the same verdicts)."""
    local = {n: sympy.Symbol(n) for n in SYMBOLS}
    signal.alarm(2)
    try:
        try:
            if gate == "tokens":
                compile(stringify_expr(text, dict(local), dict(SYMPY_GLOBALS), TRANSFORMATIONS), "<text>", "eval")
            else:
                e = parse_expr(text, local_dict=local, transformations=TRANSFORMATIONS)
        except Timeout:
            raise
        except Exception as err:  # SyntaxError, TokenError, TypeError (calling a number), ...
            return ("refused", f"SymPy: {type(err).__name__}: {err}")
        if gate != "tokens" and (not isinstance(e, sympy.Expr) or e.atoms(sympy.core.function.AppliedUndef)):
            return ("refused", f"not an expression of the grammar: {type(e).__name__}")
        try:
            python = text.replace("^", "**")
            tree = ast.parse(python, mode="eval")
            v = tree_value(tree, python, values, 30)
            if not mpmath.isfinite(v):
                return ("refused", "not a finite number")
            # the reference's own rounding: 8/sin(pi) is 1e31 at 30 digits, 1e51 at 50; robosolve's exact zero
            # is right there, so the value is no verdict
            try:
                precise = tree_value(tree, python, values, 50)
            except (ZeroDivisionError, ValueError, OverflowError, TypeError):
                precise = None
            if precise is None or not (abs(precise - v) <= mpmath.mpf(10) ** -15 * abs(v) or abs(precise - v) <= mpmath.mpf(10) ** -25):
                return ("skip", "Python's value depends on its precision (an exact zero that 30 digits round)")
            return ("ok", float(v), float(abs(v)) if abs(v) < mpmath.mpf(10) ** 300 else 1e301)
        except Timeout:
            raise
        except (ZeroDivisionError, ValueError, OverflowError, TypeError) as err:  # 1/0, 0**-1, log(0), atan2(z)
            return ("refused", f"{type(err).__name__}: {err}", lenient_value(tree, python, values))
        except NameError as err:  # a name without a value (a mutated one, E, a function as a value): no number
            return ("refused", f"no value for the name {err}", lenient_value(tree, python, values))
        except Exception as err:  # anything else mpmath cannot do
            return ("skip", f"Python/mpmath cannot evaluate it: {type(err).__name__}: {err}")
    except Timeout:
        return ("skip", "longer than 2 s")
    finally:
        signal.alarm(0)


def ask_robosolve(tool, header, texts, seconds=5):
    """The tool's answer for each text, one at a time; a text it takes longer than `seconds` over is "timeout"
    (the tool is then restarted for the rest)."""
    answers = []
    proc = None
    for text in texts:
        if proc is None:
            proc = subprocess.Popen([tool], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
            proc.stdin.write(header + "\n")
        proc.stdin.write(text + "\n")
        proc.stdin.flush()
        ready, _, _ = select.select([proc.stdout], [], [], seconds)
        line = proc.stdout.readline() if ready else None
        if line is None or line == "":
            rc = proc.poll()
            proc.kill()
            proc.wait()
            answers.append("timeout" if line is None else f"crash exit {rc}")
            proc = None
            continue
        answers.append(line.rstrip("\n"))
    if proc is not None:
        proc.stdin.close()
        proc.wait()
    return answers


def close(x, y):
    """Equal to relative 1e-10, with an absolute floor of 1e-9 for cancellation."""
    return y is not None and (abs(x - y) <= 1e-10 * max(abs(x), abs(y)) or abs(x - y) <= 1e-9)


def init_worker():
    signal.signal(signal.SIGALRM, on_alarm)
    # a worker that needs more than 3 GB meets MemoryError (a skipped expression), not the machine's limit
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
    if hasattr(sys, "set_int_max_str_digits"):
        sys.set_int_max_str_digits(0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tool")
    ap.add_argument("--count", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--jobs", type=int, default=max(1, min(4, os.cpu_count() or 1)),
                    help="SymPy processes (default: the cores, at most 4)")
    ap.add_argument("--gate", choices=["full", "tokens"], default="full",
                    help="full: SymPy's parse_expr reads each text; tokens: its tokenizer and transformations "
                         "alone, without building SymPy's objects (for long runs: docs/robustness.md)")
    args = ap.parse_args()
    signal.signal(signal.SIGALRM, on_alarm)
    if hasattr(sys, "set_int_max_str_digits"):
        sys.set_int_max_str_digits(0)
    rng = random.Random(args.seed)
    values = {}
    for n in SYMBOLS:
        q = Fraction(rng.choice([-1, 1]) * rng.randint(1, 40), rng.randint(1, 12))
        if n in SYMBOLS[:4]:  # the symbols of exponents: small, so that no exact power at these values is huge
            q = rng.choice([Fraction(1, 2), Fraction(-1, 2), Fraction(1), Fraction(-1), Fraction(2), Fraction(3, 2),
                            Fraction(-3, 2), Fraction(1, 3)])
        values[n] = sympy.Rational(q.numerator, q.denominator)
    gen = Generator(rng)
    texts = [gen.expression() for _ in range(args.count)]
    header = " ".join(f"{n}={q}" for n, q in values.items())
    with multiprocessing.Pool(max(1, args.jobs), initializer=init_worker) as pool:
        # Python's side in the pool while robosolve answers here
        pending = pool.starmap_async(sympy_value, [(text, values, args.gate) for text in texts], chunksize=64)
        answers = ask_robosolve(args.tool, header, texts)
        theirs = pending.get()
    counts = {"both ok": 0, "both refuse": 0, "known": 0, "simplified away": 0, "past double precision": 0,
              "evaluation refusals": 0,
              "skipped": 0, "evaluation timeouts": 0}
    timeouts = []
    bad = []
    refusals = []  # robosolve refuses a value Python finds real: its numeric evaluation (never a wrong number)
    for text, answer, s in zip(texts, answers, theirs):
        verdict, _, detail = answer.partition(" ")
        if verdict == "timeout":  # GiNaC's numeric evaluation stalled (not the reader: it answered before)
            counts["evaluation timeouts"] += 1
            timeouts.append(text)
            continue
        if s[0] == "skip":
            counts["skipped"] += 1
            continue
        if verdict == "crash":
            bad.append((text, answer, s))
        elif s[0] == "ok" and verdict == "ok":
            if close(float(detail), s[1]):
                counts["both ok"] += 1
            else:
                bad.append((text, answer, s))
        elif s[0] == "refused" and verdict in ("error", "refused"):
            counts["both refuse"] += 1
        elif s[0] == "refused" and verdict == "ok":
            lenient = s[2] if len(s) > 2 else None
            if (lenient is not None and close(float(detail), lenient)) or close(float(detail),
                                                                                simplified_value(text, values)):
                counts["simplified away"] += 1  # an undefined part that both CASes drop as they read: 1^(1/0)
            else:
                bad.append((text, answer, s))
        elif s[0] == "ok" and verdict in ("error", "refused") and s[2] > 1e300:
            counts["past double precision"] += 1  # refused as too large, or its pole found at double precision
        elif s[0] == "ok" and verdict == "refused" and any(k in detail for k in KNOWN):
            counts["known"] += 1  # the same deliberate refusals, met at the values (0^0 once a and b are 0)
        elif s[0] == "ok" and verdict == "refused":
            # at the values: an intermediate past CLN's float range (exp of 1e20), a value whose digits depend on
            # the precision, tanh rounded to 1 at 17 digits and then acos or atanh of it
            counts["evaluation refusals"] += 1
            refusals.append((text, answer, s))
        elif s[0] == "ok" and verdict == "error" and any(k in detail for k in KNOWN):
            counts["known"] += 1
        else:
            bad.append((text, answer, s))
    print(f"{len(texts)} expressions (seed {args.seed}): " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    for text, answer, s in bad[:40]:
        print(f"DISAGREE: {text!r}\n  robosolve: {answer}\n  python:    {s}")
    for text, answer, s in refusals[:5]:
        print(f"EVALUATION REFUSAL: {text!r}\n  robosolve: {answer}\n  python:    {s}")
    for text in timeouts[:5]:
        print(f"EVALUATION TIMEOUT: {text!r}")
    # a stall or a refusal of the numeric evaluation at the values is no disagreement of the reader, but there
    # are few: more than 1 in 1,000 stalls or 1 in 200 refusals fail the test (the refusals, values past CLN's
    # float range or whose digits depend on the precision, run at about 4 in 10,000; stalls at none in 100,000)
    if len(timeouts) > max(3, len(texts) // 1000):
        bad.append(("", f"{len(timeouts)} evaluation timeouts", ""))
    if len(refusals) > max(3, len(texts) // 200):
        bad.append(("", f"{len(refusals)} evaluation refusals", ""))
    print(f"{len(texts) - len(bad)} passed, {len(bad)} failed")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
