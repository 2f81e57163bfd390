#!/bin/bash
# Soak test of the navigation graph (issue 16): N minutes of simulated time of repeated missions
# across config/worlds/forest20.yaml (goals alternating between x = +8 m and x = -8 m), while the
# process's resident memory, threads and open file descriptors are sampled every 2 s of wall time,
# and the graph's DDS endpoints (publishers and subscriptions per topic, counted from outside by
# `tabv topic info`) are counted after the first simulated minute and again near the end.
#
#   tools/soak.sh [--sim-minutes N] [--build DIR]      (defaults: 30, build)
#
# Writes DIR/soak/{goals.yaml,run.log,run.json,samples.csv,endpoints_*.txt} and prints a summary.
# Exits 1 if resident memory grew by more than 5 % after the first simulated minute, or if the
# thread count, the descriptor count or the endpoint count is higher at the end than after it.
set -euo pipefail

minutes=30
build=build
while [ $# -gt 0 ]; do
  case "$1" in
    --sim-minutes) minutes="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "soak.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if ! [[ "$minutes" =~ ^[0-9]+$ ]] || [ "$minutes" -lt 4 ]; then
  echo "soak.sh: --sim-minutes must be a whole number >= 4, got '$minutes'" >&2; exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
tabv="$root/$build/bin/tabv"
[ -x "$tabv" ] || { echo "soak.sh: $tabv not found: build first" >&2; exit 2; }
out="$root/$build/soak"
mkdir -p "$out"
export TABV_DDS_TAG="soak-$$"

# About 30 s of simulated time per crossing: more goals than the run can reach.
goals="$out/goals.yaml"
{
  echo "on_unreachable: skip"
  echo "default_timeout_s: 90"
  echo "goals:"
  for i in $(seq 1 $((minutes * 3))); do
    if [ $((i % 2)) -eq 1 ]; then
      echo "  - {position_m: [8.0, 0.0, 0.0], heading_rad: 0.0, modes: terrestrial, tolerance_m: 0.5, heading_tolerance_rad: 0.6}"
    else
      echo "  - {position_m: [-8.0, 0.0, 0.0], heading_rad: 3.14159, modes: terrestrial, tolerance_m: 0.5, heading_tolerance_rad: 0.6}"
    fi
  done
} > "$goals"

duration_s=$((minutes * 60))
"$tabv" run "$root/config/navigation.yaml" --seed 1 --goals "$goals" --duration "$duration_s" \
  --json "$out/run.json" > "$out/run.log" 2>&1 &
pid=$!

# Publishers + subscriptions over every topic of the domain, one line per topic in $1, the total
# in $1.total. Runs beside the sampling (it takes a second per topic).
count_endpoints() {
  local file=$1 total=0
  : > "$file"
  for topic in $("$tabv" topic list --wait 2); do
    local info pubs subs
    info=$("$tabv" topic info "$topic" --wait 1 2>/dev/null || true)
    pubs=$(echo "$info" | sed -n 's/^Publisher count: //p' | head -1)
    subs=$(echo "$info" | sed -n 's/^Subscription count: //p' | head -1)
    echo "$topic ${pubs:-0} ${subs:-0}" >> "$file"
    total=$((total + ${pubs:-0} + ${subs:-0}))
  done
  echo "$total" > "$file.total"
}

sim_now() {  # the simulated time of the last progress line, whole seconds
  local s
  s=$(grep -o 'sim *[0-9.]* s' "$out/run.log" 2>/dev/null | tail -1 | grep -o '[0-9.]*' || true)
  echo "${s%%.*}"
}

echo "wall_s,sim_s,rss_kb,threads,fds" > "$out/samples.csv"
start=$(date +%s)
base_rss="" base_threads="" base_fds="" late_started="" end_rss="" end_threads="" end_fds=""
rm -f "$out"/endpoints_*
while kill -0 "$pid" 2>/dev/null; do
  sim=$(sim_now); sim=${sim:-0}
  if [ -r "/proc/$pid/status" ]; then
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
    threads=$(awk '/^Threads:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
    fds=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
    [ -n "$rss" ] && echo "$(( $(date +%s) - start )),$sim,$rss,$threads,$fds" >> "$out/samples.csv"
    if [ -z "$base_rss" ] && [ "$sim" -ge 60 ] && [ -n "$rss" ]; then
      base_rss=$rss base_threads=$threads base_fds=$fds
      count_endpoints "$out/endpoints_first_minute.txt" &
    fi
    if [ -z "$late_started" ] && [ "$sim" -ge $((duration_s - 150)) ] && [ -n "$rss" ]; then
      late_started=1 end_rss=$rss end_threads=$threads end_fds=$fds
      count_endpoints "$out/endpoints_end.txt" &
    fi
  fi
  sleep 2
done
set +e
wait "$pid"
rc=$?
wait  # the endpoint counts
set -e
base_endpoints=$(cat "$out/endpoints_first_minute.txt.total" 2>/dev/null || true)
late_endpoints=$(cat "$out/endpoints_end.txt.total" 2>/dev/null || true)

if [ -z "$base_rss" ]; then
  echo "soak.sh: the run ended (status $rc) before one simulated minute; see $out/run.log" >&2
  exit 1
fi
if [ -z "$late_started" ]; then
  echo "soak.sh: the run ended (status $rc) before its last simulated minutes; see $out/run.log" >&2
  exit 1
fi
# The end: the sample taken when the last endpoint count started (the process still running).
max_rss=$(awk -F, 'NR > 1 && $2 >= 60 && $3 > m { m = $3 } END { print m }' "$out/samples.csv")
growth=$(awk -v b="$base_rss" -v m="$max_rss" 'BEGIN { printf "%.2f", 100 * (m - b) / b }')
# The same from the fifth simulated minute on (the map has seen most of the world by then): not a
# pass/fail figure, it tells a map still filling from a leak.
growth5=$(awk -F, 'NR > 1 && $2 >= 300 { if (b == "") b = $3; if ($3 > m) m = $3 } END {
  if (b == "") print "n/a"; else printf "%.2f %% (%d -> %d kB)", 100 * (m - b) / b, b, m }' "$out/samples.csv")
samples=$(($(wc -l < "$out/samples.csv") - 1))
echo "soak: ${minutes} min of sim time, run status $rc, $samples samples ($out/samples.csv)"
echo "  resident memory after the first sim minute ${base_rss} kB, largest after it ${max_rss} kB, near the end ${end_rss} kB: growth ${growth} %"
echo "  growth from the fifth simulated minute on: ${growth5}"
echo "  threads ${base_threads} -> ${end_threads}; open descriptors ${base_fds} -> ${end_fds} (first minute -> near the end)"
echo "  DDS endpoints (publishers + subscriptions over all topics) ${base_endpoints} -> ${late_endpoints:-not counted}"
tail -1 "$out/run.log"
fail=0
awk -v g="$growth" 'BEGIN { exit !(g > 5.0) }' && { echo "  FAIL: memory grew more than 5 %"; fail=1; }
[ "$end_threads" -gt "$base_threads" ] && { echo "  FAIL: threads grew"; fail=1; }
[ "$end_fds" -gt "$base_fds" ] && { echo "  FAIL: descriptors grew"; fail=1; }
if [ -z "$base_endpoints" ] || [ -z "$late_endpoints" ] || [ "$late_endpoints" -eq 0 ]; then
  echo "  FAIL: DDS endpoints not counted (after the first minute and near the end)"; fail=1
elif [ "$late_endpoints" -ne "$base_endpoints" ]; then
  echo "  FAIL: DDS endpoints changed"; fail=1
fi
exit $fail
