#!/usr/bin/env bash
# Fuzzes, for SECONDS (default 60), with libFuzzer + ASan + UBSan, one of two targets (FUZZ_TARGET):
#   case_fuzzer (default): the case reader and every kind's solver (fuzz/case_fuzzer.cpp), seeded from
#     cases/**/*.json, findings and coverage in tests/fuzz-corpus/;
#   expression_fuzzer: the expression reader against the tree evaluator (fuzz/expression_fuzzer.cpp), seeded from
#     fuzz/expression-seeds/, findings and coverage in tests/fuzz-corpus-expression/.
# Builds the fuzzer in build-fuzz/ with clang-14 (-O0 -gline-tables-only, assertions on) if needed (installing
# clang-14 and libclang-rt-14-dev if missing), seeds it from its seeds and its replayed corpus,
# keeps its working corpus in build-fuzz/<target>-corpus/ (across runs), and afterwards
#   - copies every crash/timeout/oom/leak input into the replayed corpus (the test suite replays them);
#   - merges the inputs that add coverage (-merge=1) into the replayed corpus, at most 300 files in all.
# Environment: FUZZ_JOBS (default 1) parallel fuzzing processes; FUZZ_NICE (default 19).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
jobs=${FUZZ_JOBS:-1}
nice=${FUZZ_NICE:-19}
bash scripts/install-deps.sh clang-14 libclang-rt-14-dev

if [ ! -f build-fuzz/CMakeCache.txt ]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O0 -gline-tables-only" \
    -DROBOSOLVE_FUZZ=ON -DROBOSOLVE_BUILD_TESTS=OFF -DROBOSOLVE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
fi
target=${FUZZ_TARGET:-case_fuzzer}
case "$target" in
  case_fuzzer) kept=tests/fuzz-corpus; dict=fuzz/case.dict; work=build-fuzz/case_fuzzer-corpus ;;
  expression_fuzzer) kept=tests/fuzz-corpus-expression; dict=fuzz/expression.dict; work=build-fuzz/expression_fuzzer-corpus ;;
  *) echo "FUZZ_TARGET is case_fuzzer or expression_fuzzer, not $target" >&2; exit 2 ;;
esac
nice -n "$nice" cmake --build build-fuzz -j"$(nproc)" --target "$target"
fuzzer=build-fuzz/$target
seeds=build-fuzz/$target-seeds
artifacts=build-fuzz/$target-artifacts

mkdir -p "$work" "$artifacts" "$seeds" "$kept"
rm -f "$seeds"/*
if [ "$target" = case_fuzzer ]; then
  find cases -name '*.json' | while read -r f; do cp "$f" "$seeds/$(echo "${f#cases/}" | tr / _)"; done
else
  cp fuzz/expression-seeds/* "$seeds/"
fi

# -fork: a crash, timeout or OOM is saved and fuzzing goes on (one process per job).
log=build-fuzz/$target-$(date -u +%Y%m%dT%H%M%S).log
echo "fuzzing for ${seconds}s (log: $log)"
set +e
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"  # GiNaC/CLN leak on exceptions
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
nice -n "$nice" "$fuzzer" -fork="$jobs" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -dict="$dict" \
  -artifact_prefix="$artifacts/" -print_final_stats=1 \
  "$work" "$seeds" "$kept" >"$log" 2>&1
status=$?
set -e
grep -E '^#[0-9]+|INFO: fuzzed|stat::|crash|timeout|oom' "$log" | tail -5 || true
[ $status -eq 0 ] || echo "libFuzzer exited with $status (see $log)"

# Findings: every crash/oom/leak input goes into the replayed corpus (named as libFuzzer names them). A
# timeout is wall-clock time: on a busy machine a bundled case can exceed it; it is kept only when it
# still takes more than 60 s run alone.
found=0
for a in "$artifacts"/*; do
  [ -f "$a" ] || continue
  name=$(basename "$a")
  [ -f "$kept/$name" ] && continue
  if [[ "$name" == timeout-* || "$name" == slow-unit-* ]] &&
     nice -n "$nice" "$fuzzer" -timeout=60 -rss_limit_mb=2048 -artifact_prefix=build-fuzz/recheck- "$a" >/dev/null 2>&1; then
    echo "not kept: $name finishes within 60 s run alone (a timeout of the busy machine)"
    continue
  fi
  cp "$a" "$kept/$name"
  found=$((found + 1))
done
echo "findings copied to $kept/: $found (all artifacts: $(find "$artifacts" -type f | wc -l))"

# New coverage: merge the working corpus into what the replayed corpus and the seeds already cover.
rm -rf build-fuzz/merge && mkdir -p build-fuzz/merge/base
cp "$kept"/* "$seeds"/* build-fuzz/merge/base/ 2>/dev/null || true
before=$(ls build-fuzz/merge/base | wc -l)
nice -n "$nice" "$fuzzer" -merge=1 -artifact_prefix=build-fuzz/merge- -timeout=30 -rss_limit_mb=2048 -max_len=4096 \
  build-fuzz/merge/base "$work" >build-fuzz/merge.log 2>&1 || echo "merge failed (build-fuzz/merge.log)"
room=$((300 - $(ls "$kept" | wc -l)))
added=0
for f in $(ls -S -r build-fuzz/merge/base); do  # smallest first
  [ $added -lt $room ] || break
  [ -f "$kept/$f" ] || [ -f "$seeds/$f" ] && continue
  cp "build-fuzz/merge/base/$f" "$kept/cov-$f"
  added=$((added + 1))
done
echo "corpus: $before inputs before the merge, $added new coverage inputs kept; $kept/ has $(ls "$kept" | wc -l) files"
