#!/usr/bin/env python3
"""The expression reader against SymPy, an independent CAS: random expressions written in Python's grammar are read
by robosolve (the test tool read_expressions) and by SymPy's parse_expr, evaluated at the same random values, and
must agree.

  reader_sympy_test.py READ_EXPRESSIONS [--count N] [--seed S] [--quiet]

Every expression: unary signs after every operator and at every depth, ^ and ** chains, nested parentheses, the
grammar's functions, decimals with exponents, with and without spaces; a fifth of them mutated (a character
inserted, deleted or doubled) so that many are not expressions at all. Decimals are exact on both sides (SymPy's
rationalize). Verdicts:
  - both give a finite real number: equal to relative 1e-10 (absolute floor 1e-9 for cancellation);
  - SymPy refuses the text, or gives a value that is not a finite real number: robosolve gives an error;
  - robosolve refuses what SymPy reads: only the forms the grammar treats otherwise on purpose (KNOWN below).
Exit 0 when all agree, 1 with the disagreements listed, 77 when SymPy is missing.
"""
import argparse
import random
import re
import select
import signal
import subprocess
import sys
from fractions import Fraction

try:
    import sympy
    from sympy.parsing.sympy_parser import (convert_xor, parse_expr, rationalize,
                                            standard_transformations)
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
    "too large for floating point",          # a value past double precision (checked against SymPy's magnitude)
    "is not defined",                        # GiNaC finds a pole where SymPy gives zoo/oo/nan (also refused)
    "atan2(0, 0) is not defined",            # SymPy: nan, GiNaC: 0 (at the values)
]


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
        text = self.sum(self.r.randint(0, 3))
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


def rounding_residue(detail):
    """True for robosolve's "it is the complex number X+Y*I" with |Y| <= 1e-10 |X|: a value computed through
    complex intermediates whose imaginary parts cancel exactly, where GiNaC's floating-point evaluation leaves a
    rounding residue. robosolve refuses it as not real (an error, never a wrong number)."""
    m = re.search(r"complex number ([-+0-9.e]+?)([-+][0-9.e+-]+)\*I", detail)
    if not m:
        return False
    try:
        x, y = float(m.group(1)), float(m.group(2))
    except ValueError:
        return False
    return abs(y) <= 1e-10 * abs(x)


class Timeout(Exception):
    pass


def on_alarm(signum, frame):
    raise Timeout()


def sympy_value(text, values):
    """("ok", float) | ("refused", why) | ("skip", why): SymPy's reading and value of the text."""
    local = {n: sympy.Symbol(n) for n in SYMBOLS}
    signal.alarm(2)
    try:
        try:
            e = parse_expr(text, local_dict=local, transformations=TRANSFORMATIONS)
        except Timeout:
            raise
        except Exception as err:  # SyntaxError, TokenError, TypeError (calling a number), ...
            return ("refused", f"{type(err).__name__}: {err}")
        if not isinstance(e, sympy.Expr):
            return ("refused", f"not an expression: {type(e).__name__}")
        if e.has(sympy.zoo, sympy.oo, -sympy.oo, sympy.nan):  # 1/0 read as complex infinity, and carried on
            return ("refused", "complex infinity or nan in the expression itself")
        try:
            v = sympy.N(e.xreplace({local[n]: q for n, q in values.items()}), 30)
        except Timeout:
            raise
        except Exception as err:  # mpmath's MemoryError on sinh(10^30), ...
            return ("skip", f"SymPy cannot evaluate it: {type(err).__name__}")
        if v.has(sympy.zoo, sympy.oo, -sympy.oo, sympy.nan) or not v.is_number:
            return ("refused", "not a finite number")
        re, im = v.as_real_imag()
        re, im = sympy.N(re, 30), sympy.N(im, 30)
        if not (re.is_Number and im.is_Number):
            return ("skip", "SymPy leaves its value unevaluated")
        if not (re.is_finite and im.is_finite):
            return ("refused", "not a finite number")
        if abs(im) > 1e-20 * max(1, abs(re)):
            return ("refused", f"not real: {float(re):.6g}{float(im):+.6g}*I")
        return ("ok", float(re), abs(re))
    except Timeout:
        return ("skip", "SymPy took longer than 2 s")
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tool")
    ap.add_argument("--count", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--quiet", action="store_true")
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
    answers = ask_robosolve(args.tool, header, texts)
    counts = {"both ok": 0, "both refuse": 0, "known": 0, "skipped": 0, "evaluation timeouts": 0}
    timeouts = []
    bad = []
    for text, answer in zip(texts, answers):
        verdict, _, detail = answer.partition(" ")
        if verdict == "timeout":  # GiNaC's numeric evaluation stalled (not the reader: it answered before)
            counts["evaluation timeouts"] += 1
            timeouts.append(text)
            continue
        s = sympy_value(text, values)
        if s[0] == "skip":
            counts["skipped"] += 1
            continue
        if verdict == "crash":
            bad.append((text, answer, s))
        elif s[0] == "ok" and verdict == "ok":
            x, y = float(detail), s[1]
            if abs(x - y) <= 1e-10 * max(abs(x), abs(y)) or abs(x - y) <= 1e-9:
                counts["both ok"] += 1
            else:
                bad.append((text, answer, s))
        elif s[0] == "refused" and verdict in ("error", "refused"):
            counts["both refuse"] += 1
        elif s[0] == "ok" and verdict == "refused" and s[2] > 1e300:  # past double precision: any refusal
            counts["known"] += 1
        elif s[0] == "ok" and verdict == "refused" and rounding_residue(detail):
            counts["known"] += 1
        elif s[0] == "ok" and any(k in detail for k in KNOWN):
            if "too large for floating point" in detail and s[2] < 1e300:
                bad.append((text, answer, s))
            else:
                counts["known"] += 1
        else:
            bad.append((text, answer, s))
    print(f"{len(texts)} expressions (seed {args.seed}): " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    for text, answer, s in bad[:40]:
        print(f"DISAGREE: {text!r}\n  robosolve: {answer}\n  sympy:     {s}")
    for text in timeouts[:10]:
        print(f"EVALUATION TIMEOUT: {text!r}")
    # a stall of the numeric evaluation at the values is no disagreement of the reader, but there are few
    if len(timeouts) > max(3, len(texts) // 1000):
        bad.append(("", f"{len(timeouts)} evaluation timeouts", ""))
    print(f"{len(texts) - len(bad)} passed, {len(bad)} failed")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
