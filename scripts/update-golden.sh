#!/usr/bin/env bash
# Rewrites tests/golden/<case>.json from the current build for every bundled case. Review the diff!
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/robosolve ] || bash scripts/build.sh --target robosolve
find cases -name '*.json' | sort | while read -r f; do
  out="tests/golden/${f#cases/}"
  mkdir -p "$(dirname "$out")"
  ./build/robosolve solve --dynamics --json "$f" > "$out"
  echo "wrote $out"
done
