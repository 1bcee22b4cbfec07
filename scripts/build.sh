#!/usr/bin/env bash
# Installs what is missing and builds robosolve in Release into build/. Extra CMake options may come in
# ROBOSOLVE_CMAKE_ARGS (CI: -DROBOSOLVE_WERROR=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# shellcheck disable=SC2086
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${ROBOSOLVE_CMAKE_ARGS:-} >/dev/null
cmake --build build -j"$(nproc)" "$@"
