#!/usr/bin/env bash
# Rewrites tests/golden/<case>.json from the current build for every bundled case, and the text (.txt) and
# LaTeX (.tex) answers of the June 2023 exam cases. Review the diff!
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/robosolve ] || bash scripts/build.sh --target robosolve
find cases -name '*.json' | sort | while read -r f; do
  out="tests/golden/${f#cases/}"
  mkdir -p "$(dirname "$out")"
  ./build/robosolve solve --dynamics --json "$f" > "$out"
  case "$f" in
    cases/june-2023/*)
      ./build/robosolve solve --dynamics "$f" > "${out%.json}.txt"
      ./build/robosolve solve --dynamics --latex "$f" > "${out%.json}.tex" ;;
  esac
  echo "wrote $out"
done
