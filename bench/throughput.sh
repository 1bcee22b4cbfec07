#!/usr/bin/env bash
# Batch throughput: solves 1,000 cases from ONE robosolve process (`solve --jsonl`, one array file of
# copies of bundled cases) with --jobs 1 and --jobs 2, and prints cases per second and peak memory
# (the maximum resident set size of the parent or of any one worker, from /usr/bin/time -v when present,
# else from getrusage(RUSAGE_CHILDREN) in a three-line Python wrapper). Two sets: NUMERIC cases (every parameter
# a number) and the MIXED set of every bundled case (symbolic ones included).
#   bench/throughput.sh [path/to/robosolve] [cases]      (default build/robosolve, 1000)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/robosolve}
N=${2:-1000}
[ -x "$BIN" ] || { echo "no executable $BIN (build it first: scripts/build.sh --target robosolve)" >&2; exit 2; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# Numeric bundled cases: every parameter has a number (q, qdot and values numeric), no symbolic answer.
NUMERIC=(
  cases/inertia/2r-vertical-numeric.json
  cases/pdgain/2r-vertical.json
  cases/tasks/3r-damped-near-singular.json
  cases/tasks/rpr-weighted.json
  cases/tasks/4r-three-levels.json
  cases/redundancy/4r-sns-velocity.json
  cases/redundancy/3r-rg.json
)
mapfile -t MIXED < <(find cases -name '*.json' | sort)

# An array file of $N cases taken in turn from the list (each file holds one case object or an array).
build_batch() {
  local out=$1; shift
  local files=("$@") i=0
  {
    echo '['
    while [ "$i" -lt "$N" ]; do
      [ "$i" -gt 0 ] && echo ','
      cat "${files[$((i % ${#files[@]}))]}"
      i=$((i + 1))
    done
    echo ']'
  } > "$out"
}

# Peak RSS in kB (the largest single process: the parent or one worker; Linux reports the maximum over a
# process and the children it waited for), output in $TMP/out.jsonl, stderr in $TMP/err.
measure() {
  if [ -x /usr/bin/time ]; then
    /usr/bin/time -v -o "$TMP/time" "$@" > "$TMP/out.jsonl" 2> "$TMP/err" || true
    peak=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$TMP/time")
  else  # getrusage(RUSAGE_CHILDREN) after the command, in a few lines of Python
    peak=$(python3 -c 'import resource, subprocess, sys
subprocess.run(sys.argv[3:], stdout=open(sys.argv[1], "w"), stderr=open(sys.argv[2], "w"))
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$TMP/out.jsonl" "$TMP/err" "$@")
  fi
}

run_set() {
  local label=$1 file=$2
  for jobs in 1 2; do
    local t0 t1
    t0=$(date +%s.%N)
    measure "$BIN" solve --jsonl --jobs "$jobs" "$file"
    t1=$(date +%s.%N)
    local lines failed
    lines=$(wc -l < "$TMP/out.jsonl")
    failed=$(grep -c '"error":' "$TMP/out.jsonl" || true)
    awk -v l="$label" -v j="$jobs" -v n="$lines" -v f="$failed" -v a="$t0" -v b="$t1" -v p="$peak" -v s="$(tail -1 "$TMP/err")" \
      'BEGIN { printf "%-8s --jobs %d: %5d cases (%d failed) in %6.2f s = %7.0f cases/s, peak RSS %s kB  [%s]\n", l, j, n, f, b - a, n / (b - a), p, s }'
  done
}

build_batch "$TMP/numeric.json" "${NUMERIC[@]}"
build_batch "$TMP/mixed.json" "${MIXED[@]}"
echo "robosolve batch throughput, $N cases per set, $(nproc) cores"
run_set numeric "$TMP/numeric.json"
run_set mixed "$TMP/mixed.json"
