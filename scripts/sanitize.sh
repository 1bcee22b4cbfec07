#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (ROBOSOLVE_SANITIZE=
# address,undefined; clang-14 as for the fuzzer, -O1, no benchmarks) in build-sanitize/ and run through
# ctest. Any sanitizer report fails its test: UBSan does not recover, ASan also checks for leaks at exit.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh clang-14 libclang-rt-14-dev
# (set before building: the build runs the sanitized robosolve to generate its man page)
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1
# GiNaC and CLN leak a few objects when an exception unwinds through them (fuzz/lsan.supp)
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# shellcheck disable=SC2086
CC=clang-14 CXX=clang++-14 cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_CXX_FLAGS=-fno-sanitize-recover=all -DROBOSOLVE_SANITIZE=address,undefined -DROBOSOLVE_BUILD_BENCH=OFF \
  "${launcher[@]}" ${ROBOSOLVE_CMAKE_ARGS:-} >/dev/null
cmake --build build-sanitize -j"$(nproc)" --target robosolve robosolve_tests
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)"
