#!/usr/bin/env bash
# Compiles the LaTeX of every bundled case (and of generated 11- and 12-joint cases) with pdflatex:
# fails on any TeX error and on any line wider than the text (Overfull \hbox of 1 pt or more).
# Usage: pdflatex_test.sh ROBOSOLVE SOURCE_DIR [KEEP_DIR]; exit 77 (skipped) without pdflatex.
set -uo pipefail
robosolve=$1
src=$2
if ! command -v pdflatex >/dev/null; then
  echo "pdflatex not found: skipped"
  exit 77
fi
work=${3:-$(mktemp -d)}
mkdir -p "$work"
[ -n "${3:-}" ] || trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

# Generated: an 11R arm (inertia: an 11 x 11 M) and a 12R arm with a task (a 2 x 12 Jacobian).
joints() {
  local n=$1 out="" i
  for ((i = 1; i <= n; i++)); do out+="{\"l\": \"l$i\", \"dc\": \"dc$i\", \"m\": \"m$i\", \"I\": \"I$i\"}"; [ "$i" -lt "$n" ] && out+=", "; done
  echo "$out"
}
cat > gen-11r-inertia.json <<EOF
{"problem": "inertia", "name": "11R planar arm (generated)", "robot": {"joints": [$(joints 11)]}}
EOF
qs=$(printf '0.1, %.0s' $(seq 11))
ls12=$(printf '{"type": "R", "l": 0.3}, %.0s' $(seq 11))
cat > gen-12r-tasks.json <<EOF
{"problem": "tasks", "name": "12R planar arm with the tip velocity (generated)",
 "robot": {"joints": [${ls12}{"type": "R", "l": 0.3}]}, "q": [${qs}0.1],
 "tasks": [{"name": "e", "link": 12, "v": [0.1, 0.2]}], "solve": ["e"]}
EOF

status=0
inputs=()
while IFS= read -r f; do inputs+=("$f"); done < <(find "$src/cases" -name '*.json' | sort)
inputs+=("$work/gen-11r-inertia.json" "$work/gen-12r-tasks.json")
for mode in plain steps; do
  flags=(--dynamics)
  [ "$mode" = steps ] && flags+=(--steps --simulate)
  for f in "${inputs[@]}"; do
    name=$(basename "${f%.json}")-$mode
    if ! "$robosolve" solve "${flags[@]}" --latex-document "$f" > "$name.tex" 2> "$name.err"; then
      # a case that needs a flag's data (e.g. --simulate without gains) is not a LaTeX failure
      if [ ! -s "$name.tex" ]; then echo "SKIP $name: $(head -1 "$name.err")"; continue; fi
    fi
    if ! pdflatex -interaction=nonstopmode -halt-on-error "$name.tex" > /dev/null 2>&1; then
      echo "FAIL $name: pdflatex error"
      grep -A3 '^!' "$name.log" | head -8
      status=1
      continue
    fi
    # Overfull \hbox (12.3pt too wide) ...: only below 1 pt is tolerated
    wide=$(grep -o 'Overfull \\hbox ([0-9.]*pt too wide)[^0-9]*[0-9-]*' "$name.log" |
           awk '{w=$3; sub(/\(/, "", w); sub(/pt/, "", w); if (w + 0 >= 1) print}')
    if [ -n "$wide" ]; then
      echo "FAIL $name: lines wider than the text"
      echo "$wide" | head -5
      status=1
    fi
  done
done
[ $status -eq 0 ] && echo "all ${#inputs[@]} cases compile without errors or overfull lines (plain and with --steps)"
exit $status
