#!/usr/bin/env bash
# Time a large sweep end to end (issue 17 part 3): wall time, the share spent writing,
# peak memory; then `check` and `merge` of the file it wrote. The load average is
# printed with each measurement: the machine may be shared.
#
#   scripts/time_big_sweep.sh [MANIFEST] [BINARY] [DIR]
#   make time-big-sweep                      # experiments/timing/big-sweep.yaml
#   make time-big-sweep BIG=experiments/timing/big-sweep-20k.yaml
set -euo pipefail
manifest=${1:-experiments/timing/big-sweep.yaml}
bin=${2:-target/release/tissuegrowth}
dir=${3:-${TMPDIR:-/tmp}/tissuegrowth-big-sweep}
mkdir -p "$dir"
out="$dir/$(basename "$manifest" .yaml).h5"
rm -f "$out" "$out.journal" "$dir/merged.h5"
rm -rf "$out.parts"

# One command under /usr/bin/time -v: its wall seconds and peak RSS (MB), and its output.
timed() {
  local label=$1; shift
  local log="$dir/$label.time"
  /usr/bin/time -v "$@" > "$dir/$label.out" 2> "$log" || {
    rc=$?; [ $rc = 1 ] || { cat "$log"; exit $rc; }
  }
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; print s}' "$log")
  rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$log")
  printf '%-8s %8.2f s wall  %6s MB peak RSS  (load: %s)\n' "$label" "$wall" "$rss" \
    "$(uptime | sed 's/.*load average: //')"
}

echo "== $manifest with $bin ($(nproc) cores, $(date -u +%FT%TZ))"
timed run "$bin" run "$manifest" -o "$out" -j 2 --force --quiet
grep 'sweep time' "$dir/run.out"
ls -l "$out" | awk '{printf "file     %.0f MB\n", $5 / 1e6}'
timed check "$bin" check "$out"
tail -n 1 "$dir/check.out"
timed merge "$bin" merge "$out" -o "$dir/merged.h5"
# Reading one run through xarray in the file (issue 17 part 2), where the venv is there.
py=.venv/bin/python
if [ -x "$py" ]; then "$py" scripts/time_open_run.py "$out"; fi
