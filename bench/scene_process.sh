#!/usr/bin/env bash
# The whole `ps1x render` process, start to exit (scene build included), as a user pays it:
# median wall time, CPU time (user + system, all threads) and peak RSS over RUNS runs per engine,
# engines taking turns so that a change of load hits every engine alike. The CPU time is the
# number to compare across machine states: on a shared machine the wall time also holds the
# waits for a core. Needs GNU time (/usr/bin/time).
#
#   bench/scene_process.sh [PS1X] [SCENE] [RUNS] [ENGINES...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
ps1x=${1:-$here/build/ps1x}
scene=${2:-$here/fixtures/scenes/figure12.json}
runs=${3:-5}
shift $(($# < 3 ? $# : 3))
engines=("$@")
[ ${#engines[@]} -gt 0 ] || engines=(reference multipass fused)
[ -x /usr/bin/time ] || { echo "scene_process.sh: needs GNU time at /usr/bin/time" >&2; exit 2; }
[ -x "$ps1x" ] || { echo "scene_process.sh: no ps1x binary at '$ps1x'" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for ((i = 0; i < runs; i++)); do
  for e in "${engines[@]}"; do
    /usr/bin/time -f "%e %U %S %M" -o "$tmp/t" "$ps1x" render "$scene" --engine "$e" >/dev/null
    cat "$tmp/t" >>"$tmp/$e"
  done
done
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
printf '%-10s %9s %9s %9s  (%s runs, %s, load %s)\n' engine wall_s cpu_s rss_MB "$runs" \
  "$(basename "$scene")" "$(cut -d' ' -f1-3 /proc/loadavg)"
for e in "${engines[@]}"; do
  wall=$(awk '{print $1}' "$tmp/$e" | median)
  cpu=$(awk '{print $2 + $3}' "$tmp/$e" | median)
  rss=$(awk '{print $4 / 1024}' "$tmp/$e" | median)
  printf '%-10s %9.2f %9.2f %9.0f\n' "$e" "$wall" "$cpu" "$rss"
done
