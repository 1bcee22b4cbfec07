#!/usr/bin/env python3
"""The JSON Schema of `robosolve schema` against the bundled cases and the bad-input fixtures.

usage: validate_cases.py ROBOSOLVE REPO_ROOT

- the schema is a valid draft 2020-12 schema (all kinds, and each kind's own);
- every bundled case under cases/ is valid (against the all-kinds schema and against its kind's schema);
- every fixture in tests/fixtures/bad/*.json is refused both by the schema and by robosolve (exit 1, and the
  error names the expected path where one is listed below).
Exits 77 (ctest's SKIP_RETURN_CODE) when the jsonschema module is missing.
"""
import glob
import json
import os
import subprocess
import sys

try:
    import jsonschema
except ImportError:
    print("SKIP: the python3 jsonschema module is missing (Debian: apt-get install python3-jsonschema)")
    sys.exit(77)

# fixture -> what robosolve's one-line error must contain (the JSON path of the fault)
EXPECTED = {
    "unknown-top-level-field.json": ": robots: unknown field",
    "unknown-robot-field.json": ": robot.joint: unknown field",
    "unknown-joint-field.json": ": robot.joints[0].mass: unknown field",
    "mass-true.json": ": robot.joints[1].m: expected a number or expression, got true",
    "joint-type-x.json": ": robot.joints[0].type: expected \"R\" or \"P\"",
    "unknown-problem.json": ": problem: unknown problem kind \"motion\"",
    "missing-problem.json": ": problem: missing field",
    "problem-not-string.json": ": problem: expected a string",
    "tasks-not-array.json": ": tasks: expected an array",
    "bad-coordinates.json": ": coordinates: expected \"dh\" or \"absolute\"",
    "q-not-array.json": ": q: expected an array",
    "gravity-three-entries.json": ": robot.gravity: expected 2 entries",
    "empty-expression.json": ": robot.joints[0].l: empty expression",
    "payload-without-mass.json": ": robot.payload.m: missing field",
    "robot-without-joints.json": ": robot.joints: missing field",
    "name-not-string.json": ": name: expected a string",
    "dynamics-not-bool.json": ": dynamics: expected true or false",
    "model-not-matrix.json": ": model.M[0]: expected a row",
    "tasks-qdot-without-redundancy.json": ": qdot: unknown field",
    "task-unknown-field.json": ": tasks[0].vel: unknown field",
    "objective-unknown-type.json": ": redundancy[0].null.objective.type: expected \"joint_range\"",
    "request-bad-method.json": ": redundancy[0].method: expected \"pg\", \"rg\" or \"sns\"",
    "request-weights-not-M.json": ": redundancy[0].weights: expected \"M\"",
    "profile-foreign-parameter.json": ": trajectory.joints[0].t_switch: not a parameter of the cubic profile",
    "profile-unknown.json": ": trajectory.joints[0].profile: expected one of cubic",
    "values-not-scalar.json": ": values.m1: expected a number or expression, got an array",
    "empty-array.json": ": the file holds no case",
    "array-with-a-bad-case.json": ": [1].robot.joints[0].mass: unknown field",
    "not-an-object.json": ": expected a case object or an array of cases",
}


def schema_of(robosolve, kind=None):
    out = subprocess.run([robosolve, "schema"] + ([kind] if kind else []), capture_output=True, text=True, check=True)
    schema = json.loads(out.stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def first_error(validator, instance):
    err = jsonschema.exceptions.best_match(validator.iter_errors(instance))
    return None if err is None else f"{'/'.join(map(str, err.absolute_path)) or '(root)'}: {err.message[:200]}"


def main():
    robosolve, root = sys.argv[1], sys.argv[2]
    passed, failed = 0, []

    def check(ok, what):
        nonlocal passed
        if ok:
            passed += 1
        else:
            failed.append(what)

    every = schema_of(robosolve)
    kinds = every.schema["$defs"]["case"]["properties"]["problem"]["enum"]
    by_kind = {k: schema_of(robosolve, k) for k in kinds}

    cases = sorted(glob.glob(os.path.join(root, "cases", "**", "*.json"), recursive=True))
    check(len(cases) > 0, "no bundled case found under cases/")
    for path in cases:
        rel = os.path.relpath(path, root)
        with open(path) as f:
            data = json.load(f)
        err = first_error(every, data)
        check(err is None, f"{rel}: refused by the schema: {err}")
        for case in data if isinstance(data, list) else [data]:
            kind = case.get("problem")
            err = first_error(by_kind[kind], case) if kind in by_kind else "no such kind"
            check(err is None, f"{rel}: refused by the {kind} schema: {err}")
            other = next(k for k in kinds if k != kind)
            check(first_error(by_kind[other], case) is not None, f"{rel}: accepted by the {other} schema")

    bad = sorted(glob.glob(os.path.join(root, "tests", "fixtures", "bad", "*.json")))
    check(len(bad) >= 15, f"expected at least 15 bad-input fixtures, found {len(bad)}")
    for path in bad:
        name = os.path.basename(path)
        with open(path) as f:
            data = json.load(f)
        check(first_error(every, data) is not None, f"{name}: accepted by the schema")
        run = subprocess.run([robosolve, "solve", path], capture_output=True, text=True, timeout=120)
        check(run.returncode == 1, f"{name}: robosolve exited {run.returncode}, expected 1 ({run.stderr.strip()[:200]})")
        want = EXPECTED.get(name)
        check(want is not None, f"{name}: no expected error listed in validate_cases.py")
        if want is not None:
            check(want in run.stderr, f"{name}: robosolve said {run.stderr.strip()[:300]!r}, expected {want!r}")
    for name in sorted(set(EXPECTED) - {os.path.basename(p) for p in bad}):
        check(False, f"{name}: listed in validate_cases.py but missing from tests/fixtures/bad")

    for what in failed:
        print("FAIL:", what)
    print(f"{passed} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
