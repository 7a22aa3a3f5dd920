#!/usr/bin/env bash
# Performance measurement (docs/performance.md): builds the step benchmark and the program in
# Release, runs the benchmark (3 repetitions, medians), prints markdown tables made from its
# JSON output, then measures the peak resident memory of `meniscus run` for 3D blocks of about
# 1e5 and 1e6 particles (5 steps, no frames).
#
# Usage: bash scripts/benchmark.sh [extra Google Benchmark flags, e.g. --benchmark_filter=3d]
# Environment: MENISCUS_BUILD_DIR (default: build), MENISCUS_NATIVE=OFF for a portable build
# (default ON, as scripts/build.sh), MENISCUS_SKIP_MEMORY=1 to skip the runs.
# Output: results/bench/step_benchmark.json (Google Benchmark JSON), results/bench/memory.json,
# results/bench/tables.md (the tables printed here).
# Takes about 5 minutes on 2 cores; run it on an otherwise idle machine, since the 2-thread
# figures suffer most from anything else running.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${MENISCUS_BUILD_DIR:-build}"
out_dir="results/bench"
json="$out_dir/step_benchmark.json"
memory_json="$out_dir/memory.json"
tables="$out_dir/tables.md"
mkdir -p "$out_dir"

# ---- build
generator=()
[[ -f "$build_dir/CMakeCache.txt" ]] || generator=(-G Ninja)
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DMENISCUS_NATIVE="${MENISCUS_NATIVE:-ON}" \
  -DMENISCUS_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build_dir" --target step_benchmark meniscus

# ---- is the machine idle? (warn only: the figures are still written)
busy_percent() {
  local a b
  read -r -a a < <(head -1 /proc/stat)
  sleep 1
  read -r -a b < <(head -1 /proc/stat)
  local total=0 i
  for i in 1 2 3 4 5 6 7 8; do total=$((total + b[i] - a[i])); done
  local idle=$((b[4] - a[4] + b[5] - a[5]))
  echo $((total > 0 ? 100 * (total - idle) / total : 0))
}
busy="$(busy_percent)"
if ((busy > 10)); then
  echo "warning: the processors were ${busy} % busy before the benchmark; timings will be noisy" >&2
fi

# ---- the benchmark
"$build_dir/bench/step_benchmark" \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_format=console \
  --benchmark_out="$json" --benchmark_out_format=json "$@"

# ---- peak memory of whole runs: 3D boxes of 46^3 = 97 336 and 100^3 = 1 000 000 particles
if [[ "${MENISCUS_SKIP_MEMORY:-0}" != 1 ]]; then
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  memory_rows=()
  for side in 46 100; do
    size="$(python3 -c "print(repr($side * 2.5e-4))")"
    cat >"$work/block_$side.toml" <<EOF
name = "memory_block_$side"
dimension = 3
[fluid]
density = 1000.0
viscosity = 1.0e-3
sound_speed = 20.0
surface_tension = 0.0
[discretization]
spacing = 2.5e-4
[time]
end = 1.0
max_steps = 5
[[body]]
shape = "box"
center = [0.0, 0.0, 0.0]
size = [$size, $size, $size]
[output]
formats = []
EOF
    "$build_dir/app/meniscus" run "$work/block_$side.toml" --out "$work/out_$side" -q -t 2
    memory_rows+=("$work/out_$side/summary.json")
  done
  python3 - "$memory_json" "${memory_rows[@]}" <<'PY'
import json
import sys

out, files = sys.argv[1], sys.argv[2:]
rows = []
for f in files:
    with open(f) as fh:
        s = json.load(fh)
    rows.append({
        "particles": s["particles"],
        "steps": s["steps"],
        "threads": s["threads"],
        "peak_rss_bytes": s["peak_rss_bytes"],
        "engine_bytes_per_particle": s["engine_bytes_per_particle"],
        "particle_steps_per_second": s["particle_steps_per_second"],
    })
with open(out, "w") as fh:
    json.dump(rows, fh, indent=2)
PY
fi

# ---- tables and targets
python3 - "$json" "$memory_json" <<'PY' | tee "$tables"
import json
import os
import re
import sys

bench_file, memory_file = sys.argv[1], sys.argv[2]
with open(bench_file) as fh:
    report = json.load(fh)

# Medians by (kind, dim, nominal n, threads).
median = {}
for b in report["benchmarks"]:
    if b.get("aggregate_name", "median") != "median":
        continue
    m = re.match(r"(step|neighbour_build)/(\d)d/n:(\d+)/threads:(\d+)", b["run_name"])
    if m:
        median[(m[1], int(m[2]), int(m[3]), int(m[4]))] = b

def fmt_rate(x):
    return f"{x:.3g}".replace("e+0", "e").replace("e+", "e")

ctx = report.get("context", {})
print(f"Machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz; "
      f"{ctx.get('date')}; {ctx.get('executable')}")
print()
print("| dim | particles | threads | neighbours / particle | particle-steps/s | "
      "per core | ns / particle-step | speed-up 2 vs 1 | bytes / particle |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
steps = sorted(k for k in median if k[0] == "step")
for key in steps:
    _, dim, n, threads = key
    b = median[key]
    rate = b["items_per_second"]
    speedup = "–"
    one = median.get(("step", dim, n, 1))
    if threads == 2 and one:
        speedup = f"{rate / one['items_per_second']:.2f}"
    print(f"| {dim}D | {int(b['particles'])} | {threads} | {b['neighbours_per_particle']:.1f} | "
          f"{fmt_rate(rate)} | {fmt_rate(rate / threads)} | {b['ns_per_particle_step']:.0f} | "
          f"{speedup} | {b['bytes_per_particle']:.0f} |")

builds = sorted(k for k in median if k[0] == "neighbour_build")
if builds:
    print()
    print("Neighbour-list build alone (CellList::build, 1 thread):")
    print()
    print("| dim | particles | ms / build | ns / particle | share of a 1-thread step |")
    print("|---|---:|---:|---:|---:|")
    for key in builds:
        _, dim, n, _ = key
        b = median[key]
        step = median.get(("step", dim, n, 1))
        share = f"{100 * b['real_time'] / step['real_time']:.0f} %" if step else "–"
        print(f"| {dim}D | {int(b['particles'])} | {b['real_time']:.3g} | "
              f"{b['ns_per_particle_step']:.0f} | {share} |")

memory = []
if os.path.exists(memory_file):
    with open(memory_file) as fh:
        memory = json.load(fh)
    print()
    print("Whole runs (`meniscus run`, 3D block, 5 steps, no frames):")
    print()
    print("| particles | peak RSS (MB) | peak RSS / particle (B) | engine bytes / particle |")
    print("|---:|---:|---:|---:|")
    for r in memory:
        print(f"| {r['particles']} | {r['peak_rss_bytes'] / 1e6:.0f} | "
              f"{r['peak_rss_bytes'] / r['particles']:.0f} | "
              f"{r['engine_bytes_per_particle']:.0f} |")

# Targets.
def verdict(ok):
    return "PASS" if ok else "NOT MET"

print()
print("Targets:")
print()
for dim, need in ((3, 4e5), (2, 1e6)):
    b = median.get(("step", dim, 100000, 1))
    if b:
        r = b["items_per_second"]
        print(f"- {dim}D, 1e5 particles, 1 thread: {fmt_rate(r)} particle-steps/s per core "
              f"(target >= {fmt_rate(need)}): {verdict(r >= need)}")
for dim in (2, 3):
    for threads in (1, 2):
        ns = [median[("step", dim, n, threads)]["ns_per_particle_step"]
              for n in (10000, 100000, 1000000) if ("step", dim, n, threads) in median]
        if len(ns) == 3:
            ratio = max(ns) / min(ns)
            print(f"- {dim}D, {threads} thread(s): ns per particle-step 1e4..1e6 max/min = "
                  f"{ratio:.2f} (target <= 1.20): {verdict(ratio <= 1.2)}")
for dim in (2, 3):
    for n in (100000, 1000000):
        one, two = median.get(("step", dim, n, 1)), median.get(("step", dim, n, 2))
        if one and two:
            s = two["items_per_second"] / one["items_per_second"]
            print(f"- {dim}D, {n} particles: 2 threads / 1 thread = {s:.2f} "
                  f"(target >= 1.70): {verdict(s >= 1.7)}")
for r in memory:
    per = r["peak_rss_bytes"] / r["particles"]
    print(f"- 3D, {r['particles']} particles: peak RSS {per:.0f} B/particle, engine "
          f"{r['engine_bytes_per_particle']:.0f} B/particle (target <= 1024): "
          f"{verdict(per <= 1024 and r['engine_bytes_per_particle'] <= 1024)}")
PY
