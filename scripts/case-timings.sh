#!/usr/bin/env bash
# Wall time of each paper case on this machine, estimated from a short run: each case runs
# STEPS steps (default 100) with 1 and with 2 threads, no frames; the time per step (from
# summary.json's stage_seconds, set-up excluded) times the steps the full run takes (end / dt)
# plus the set-up time gives the estimate. Prints a markdown table (docs/performance.md) and
# the share of the step in each stage.
#   bash scripts/case-timings.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-100}
exe=build/app/meniscus
out=results/case-timings
mkdir -p "$out"
echo "| case | particles | steps to end | 1 thread: s/step | est. wall, 1 thread | 2 threads: s/step | est. wall, 2 threads | detection | density | reconstruction + force | forces | rest |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for case in cases/*.toml; do
  name=$(basename "$case" .toml)
  for t in 1 2; do
    "$exe" run "$case" --out "$out/${name}_t$t" --threads "$t" --quiet \
      --set time.max_steps="$steps" --set 'output.formats=[]' --set output.every=1.0 \
      --set relax.capillary_times=0 >/dev/null
  done
  python3 - "$out/${name}_t1/summary.json" "$out/${name}_t2/summary.json" "$case" <<'PY'
import json, sys, tomllib
s1, s2 = (json.load(open(p)) for p in sys.argv[1:3])
end = tomllib.load(open(sys.argv[3], 'rb'))['time']['end']
def per_step(s):
    st = s['stage_seconds']
    return sum(st.values()) / s['steps'], sum(st.values())
full = end / s1['dt']
row = []
for s in (s1, s2):
    ps, loop = per_step(s)
    setup = s['wall_seconds'] - loop
    row += [f"{ps:.4f}", f"{(ps * full + setup) / 60:.1f} min"]
st = s1['stage_seconds']; tot = sum(st.values())
share = lambda k: f"{100 * st[k] / tot:.0f} %"
rest = (st['neighbours'] + st['integration']) / tot
print(f"| {s1['case_name']} | {s1['particles']} | {full:.0f} | {row[0]} | {row[1]} | {row[2]} | {row[3]} | "
      f"{share('detection')} | {share('density')} | {share('reconstruction')} | {share('forces')} | {100 * rest:.0f} % |")
PY
done
