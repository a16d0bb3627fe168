#!/usr/bin/env bash
# Instructions per unit of work on each hot path, counted with callgrind: repeatable whatever
# else runs on the machine, unlike criterion's throughputs (docs/performance.md, "Instruction
# counts").
#
#   bash benches/instructions.sh                 # every path
#   bash benches/instructions.sh 1d/ 3axis/      # the paths whose name starts with one of these
#
# Each path of benches/instructions.rs runs under `valgrind --tool=callgrind` twice, with its
# work repeated R1 and R2 times after one set-up; (count(R2) − count(R1)) / (units(R2) −
# units(R1)) is the cost of one unit, set-up and start-up cancelled. The release bench profile
# of the default target is measured (no target-cpu=native), as criterion measures it.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "valgrind is needed (apt install valgrind)"; exit 1; }
R1="${R1:-1}"
R2="${R2:-3}"
bin="$(cargo bench --bench instructions --no-run --message-format=json 2>/dev/null \
  | python3 -c 'import json,sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "instructions" and m.get("executable"):
        print(m["executable"])')"
[ -x "$bin" ] || { echo "could not build benches/instructions.rs"; exit 1; }

count() { # path repeats -> "instructions units"
  local out
  out="$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" 2>&1)"
  local ir units
  ir="$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' <<<"$out")"
  units="$(sed -n 's/.*units \([0-9]*\).*/\1/p' <<<"$out")"
  [ -n "$ir" ] && [ -n "$units" ] || { echo "no count for $1: $out" >&2; exit 1; }
  echo "$ir $units"
}

printf '%-28s %14s  %s\n' "path" "instructions" "per"
"$bin" | while IFS=$'\t' read -r path unit; do
  if [ "$#" -gt 0 ]; then
    keep=0
    for prefix in "$@"; do [[ "$path" == "$prefix"* ]] && keep=1; done
    [ "$keep" = 1 ] || continue
  fi
  read -r i1 u1 <<<"$(count "$path" "$R1")"
  read -r i2 u2 <<<"$(count "$path" "$R2")"
  per="$(python3 -c "print(f'{($i2 - $i1) / ($u2 - $u1):.1f}')")"
  printf '%-28s %14s  %s\n' "$path" "$per" "$unit"
done
