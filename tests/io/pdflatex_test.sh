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

qs=$(printf '0.1, %.0s' $(seq 11))
# Generated: an 11R arm (inertia: an 11 x 11 M) and a 12R arm with a task (a 2 x 12 Jacobian).
joints() {
  local n=$1 out="" i
  for ((i = 1; i <= n; i++)); do out+="{\"l\": \"l$i\", \"dc\": \"dc$i\", \"m\": \"m$i\", \"I\": \"I$i\"}"; [ "$i" -lt "$n" ] && out+=", "; done
  echo "$out"
}
# (numbers: symbolic results stop at 10 joints; the numeric 11 x 11 M at q still needs more than
# amsmath's 10 matrix columns)
nums=$(for ((i = 1; i <= 11; i++)); do printf '"l%d": 0.3, "dc%d": 0.15, "m%d": 1, "I%d": 0.01, ' $i $i $i $i; done)
cat > gen-11r-inertia.json <<EOF
{"problem": "inertia", "name": "11R planar arm (generated)", "robot": {"joints": [$(joints 11)]},
 "values": {${nums%, }}, "q": [${qs%, }]}
EOF
ls12=$(printf '{"type": "R", "l": 0.3}, %.0s' $(seq 11))
cat > gen-12r-tasks.json <<EOF
{"problem": "tasks", "name": "12R planar arm with the tip velocity (generated)",
 "robot": {"joints": [${ls12}{"type": "R", "l": 0.3}]}, "q": [${qs}0.1],
 "tasks": [{"name": "e", "link": 12, "v": [0.1, 0.2]}], "solve": ["e"]}
EOF

# A name with letters outside ASCII (Greek, accented, CJK): each reaches pdflatex as something it knows.
cat > gen-greek-name.json <<EOF
{"problem": "inertia", "name": "Robot μ, Ω-arm (é, 中, Þór ð)", "robot": {"joints": [{"l": 1, "m": 1}]}, "q": [0.1]}
EOF

status=0
inputs=()
while IFS= read -r f; do inputs+=("$f"); done < <(find "$src/cases" -name '*.json' | sort)
inputs+=("$work/gen-11r-inertia.json" "$work/gen-12r-tasks.json" "$work/gen-greek-name.json")
# One document of all cases per mode (pdflatex runs are slow); a failure is traced back to its case
# by the "% robosolve KIND: NAME" comment above the reported line.
caseAt() { head -n "$2" "$1" | grep '^% robosolve ' | tail -1; }
for mode in plain steps; do
  flags=(--dynamics)
  [ "$mode" = steps ] && flags+=(--steps)
  name=all-$mode
  "$robosolve" solve "${flags[@]}" --latex-document "${inputs[@]}" > "$name.tex" 2> "$name.err"
  [ -s "$name.err" ] && { echo "robosolve errors ($mode):"; cat "$name.err"; status=1; }
  if ! pdflatex -interaction=nonstopmode -halt-on-error "$name.tex" > /dev/null 2>&1; then
    echo "FAIL $name: pdflatex error"
    grep -A3 '^!' "$name.log" | head -8
    line=$(grep -o '^l\.[0-9]*' "$name.log" | head -1 | tr -d 'l.')
    [ -n "$line" ] && echo "  in $(caseAt "$name.tex" "$line")"
    status=1
    continue
  fi
  # Overfull \hbox (12.3pt too wide) ... at line(s) N: only below 1 pt is tolerated
  while read -r pts line; do
    echo "FAIL $mode: a line ${pts} pt wider than the text at $name.tex:$line, in $(caseAt "$name.tex" "$line")"
    status=1
  done < <(grep -o 'Overfull \\hbox ([0-9.]*pt too wide)[^0-9]*[0-9]*' "$name.log" |
           sed -E 's/.*\(([0-9.]+)pt too wide\)[^0-9]*([0-9]+)$/\1 \2/' | awk '$1 + 0 >= 1')
  pages=$(grep -o 'Output written on .*(\([0-9]*\) page' "$name.log" | grep -o '([0-9]*' | tr -d '(')
  echo "$mode: ${#inputs[@]} cases, ${pages:-?} pages"
done
[ $status -eq 0 ] && echo "all ${#inputs[@]} cases compile without errors or overfull lines (plain and with --steps)"
exit $status
