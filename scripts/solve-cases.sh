#!/usr/bin/env bash
# Installs, builds, and solves every bundled case in cases/, printing the results.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --target robosolve
find cases -name '*.json' | sort | while read -r f; do
  echo "=================================================================== $f"
  ./build/robosolve solve --dynamics "$f"
done
