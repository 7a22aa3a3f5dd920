#!/usr/bin/env bash
# Performance measurement (docs/performance.md): builds the step and surface benchmarks and the
# program in Release, runs both benchmarks (3 repetitions, medians), prints markdown tables made
# from their JSON output, then measures the peak resident memory of `meniscus run` for 3D blocks
# of about 1e5 and 1e6 particles (5 steps, no frames).
#
# Usage: bash scripts/benchmark.sh [extra Google Benchmark flags, e.g. --benchmark_filter=3d]
# Environment: MENISCUS_BUILD_DIR (default: build), MENISCUS_RESULTS_DIR (default: results/bench),
# MENISCUS_NATIVE=OFF for a portable build (default ON, as scripts/build.sh),
# MENISCUS_SKIP_MEMORY=1 to skip the runs, MENISCUS_SKIP_SURFACE=1 to skip the surface benchmark.
# Output, in the results folder: step_benchmark.json and surface_benchmark.json (Google Benchmark
# JSON), memory.json, tables.md (the tables printed here).
# Takes about 10 minutes on 2 cores (step benchmark 5, surface benchmark 4, memory runs 1); run
# it on an otherwise idle machine, since the 2-thread figures suffer most from anything else
# running.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${MENISCUS_BUILD_DIR:-build}"
out_dir="${MENISCUS_RESULTS_DIR:-results/bench}"
json="$out_dir/step_benchmark.json"
surface_json="$out_dir/surface_benchmark.json"
memory_json="$out_dir/memory.json"
tables="$out_dir/tables.md"
mkdir -p "$out_dir"

# ---- build
generator=()
[[ -f "$build_dir/CMakeCache.txt" ]] || generator=(-G Ninja)
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DMENISCUS_NATIVE="${MENISCUS_NATIVE:-ON}" \
  -DMENISCUS_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build_dir" --target step_benchmark surface_benchmark meniscus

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
if [[ "${MENISCUS_SKIP_SURFACE:-0}" != 1 ]]; then
  "$build_dir/bench/surface_benchmark" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_format=console \
    --benchmark_out="$surface_json" --benchmark_out_format=json "$@"
else
  rm -f "$surface_json"
fi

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
fill = "lattice"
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

# ---- the free-surface treatment: the step with it on, and detection / reconstruction alone
python3 - "$json" "$surface_json" <<'PY' | tee -a "$tables"
import json
import os
import re
import sys

step_file, surface_file = sys.argv[1], sys.argv[2]

def load(path):
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        return []
    with open(path) as fh:
        return json.load(fh).get("benchmarks", [])

def medians(benchmarks, pattern):
    """run_name match groups -> the median entry (or the single run without repetitions)."""
    out = {}
    for b in benchmarks:
        if b.get("aggregate_name", "median") != "median":
            continue
        m = re.match(pattern, b["run_name"])
        if m:
            out[m.groups()] = b
    return out

def verdict(ok):
    return "PASS" if ok else "NOT MET"

steps = medians(load(step_file), r"(step|step_surface)/(\d)d/n:(\d+)/threads:(\d+)")
surface = medians(load(surface_file),
                  r"(detect|reconstruct_paper|reconstruct_high_order)/(\d)d/(block|ball)/"
                  r"n:(\d+)/threads:(\d+)/shape:\d/jitter:(\d+)")
targets = []

# -- the step with the surface treatment ([surface] model = "zhang2010"), 1 thread
rows = sorted((int(k[1]), int(k[2])) for k in steps if k[0] == "step_surface" and k[3] == "1")
ratio_3d = None
if rows:
    print()
    print("Step with the surface treatment (model zhang2010, paper reconstruction, no surface "
          "tension), 1 thread; times in ns per particle-step; detect + reconstruct = both, twice, "
          "on the step's own state; rest = step - (detect + reconstruct):")
    print()
    print("| dim | particles | surface particles | step, model none | step, zhang2010 | "
          "detect + reconstruct | rest | (detect + reconstruct) / rest | "
          "(detect + reconstruct) / step none | Eq 2 sweeps / evaluation |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for dim, n in rows:
        b = steps[("step_surface", str(dim), str(n), "1")]
        bare = steps.get(("step", str(dim), str(n), "1"))
        total, part = b["ns_per_particle_step"], b["surface_ns_per_particle_step"]
        rest = total - part
        bare_ns = bare["ns_per_particle_step"] if bare else float("nan")
        if dim == 3 and n == 100000:
            ratio_3d = (part / rest, part / bare_ns)
        print(f"| {dim}D | {int(b['particles'])} | {int(b['surface_particles'])} | {bare_ns:.0f} | "
              f"{total:.0f} | {part:.0f} | {rest:.0f} | {part / rest:.2f} | {part / bare_ns:.2f} | "
              f"{b['shepard_sweeps']:.0f} |")
    for dim in (2, 3):
        ns = [steps[("step_surface", str(dim), str(n), "1")]["ns_per_particle_step"]
              for n in (10000, 100000, 1000000) if ("step_surface", str(dim), str(n), "1") in steps]
        if len(ns) >= 2:
            span = "1e4..1e6" if len(ns) == 3 else "1e4..1e5"
            targets.append(f"{dim}D step with the surface treatment, 1 thread: ns per particle-step "
                           f"{span} max/min = {max(ns) / min(ns):.2f} (target <= 1.20): "
                           f"{verdict(max(ns) / min(ns) <= 1.2)}")
if ratio_3d:
    targets.append(f"3D, 1e5 particles, 1 thread: (detection + reconstruction) / (rest of the step) "
                   f"= {ratio_3d[0]:.2f} (target <= 3): {verdict(ratio_3d[0] <= 3.0)}; against the "
                   f"bare step (model none) {ratio_3d[1]:.2f}: {verdict(ratio_3d[1] <= 3.0)}")

# -- detection and reconstruction alone
ops = ("detect", "reconstruct_paper", "reconstruct_high_order")
configs = sorted({(int(k[1]), k[2] == "ball", int(k[3]), int(k[4]), -int(k[5])) for k in surface})
if configs:
    print()
    print("Detection and reconstruction alone (ns per particle / ns per surface particle; "
          "jitter: uniform offsets of up to that % of dx per component):")
    print()
    print("| dim | shape | particles | surface particles | threads | jitter | detect | "
          "reconstruct paper | reconstruct high_order | exact coverage tests |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for dim, ball, n, threads, jitter in configs:
        key = lambda op: (op, str(dim), "ball" if ball else "block", str(n), str(threads), str(-jitter))
        cells, first = [], None
        for op in ops:
            b = surface.get(key(op))
            first = first or b
            cells.append(f"{b['ns_per_particle']:.3g} / {b['ns_per_surface_particle']:.3g}" if b else "–")
        d = surface.get(key("detect"))
        exact = f"{100 * d['exact_test_fraction']:.1f} %" if d and "exact_test_fraction" in d else "–"
        share = 100 * first["surface_particles"] / first["particles"]
        print(f"| {dim}D | {'ball' if ball else 'block'} | {int(first['particles'])} | "
              f"{int(first['surface_particles'])} ({share:.1f} %) | {threads} | {-jitter} % | "
              + " | ".join(cells) + f" | {exact} |")

    # Per particle across sizes (1 thread, jittered), and a two-term cost model
    # t = a (N - S) + b S fitted to the six sizes/shapes (relative least squares).
    print()
    print("Across sizes (1 thread, 5 % jitter): max/min over 1e4..1e6 of ns per particle "
          "(per surface particle); a, b: fit of t = a (interior particles) + b (surface particles):")
    print()
    print("| dim | operation | block: max/min per particle | ball: max/min per particle | "
          "block: max/min per surface particle | ball: max/min per surface particle | "
          "a (ns / interior particle) | b (ns / surface particle) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for dim in (2, 3):
        series = {}
        for op in ops + ("detect+paper",):
            row, points = [], []
            for shape in ("block", "ball"):
                per, per_s = [], []
                for n in (10000, 100000, 1000000):
                    parts = ("detect", "reconstruct_paper") if op == "detect+paper" else (op,)
                    bs = [surface.get((o, str(dim), shape, str(n), "1", "5")) for o in parts]
                    if not all(bs):
                        continue
                    t = sum(x["real_time"] for x in bs)  # ms (Unit kMillisecond)
                    big_n, s = bs[0]["particles"], bs[0]["surface_particles"]
                    per.append(1e6 * t / big_n)
                    per_s.append(1e6 * t / s)
                    points.append((big_n - s, s, 1e6 * t))
                series[(op, shape)] = per
                row.append((per, per_s))
            if not points:
                continue
            # Minimise sum ((a x + b y - t) / t)^2.
            sxx = sum(x * x / t ** 2 for x, y, t in points)
            sxy = sum(x * y / t ** 2 for x, y, t in points)
            syy = sum(y * y / t ** 2 for x, y, t in points)
            sxt = sum(x / t for x, y, t in points)
            syt = sum(y / t for x, y, t in points)
            det = sxx * syy - sxy * sxy
            a = (sxt * syy - syt * sxy) / det if det else float("nan")
            b = (sxx * syt - sxy * sxt) / det if det else float("nan")
            ratio = lambda v: f"{max(v) / min(v):.2f}" if len(v) == 3 else "–"
            # A fitted cost below 1 % of the other is noise (2D detection costs the same
            # everywhere, reconstruction nothing inside): shown as ~0.
            show = lambda v, other: "~0" if v < 0.01 * other else f"{v:.0f}"
            print(f"| {dim}D | {op} | {ratio(row[0][0])} | {ratio(row[1][0])} | {ratio(row[0][1])} | "
                  f"{ratio(row[1][1])} | {show(a, b)} | {show(b, a)} |")
        for shape in ("block", "ball"):
            per = series.get(("detect+paper", shape), [])
            if len(per) == 3:
                r = max(per) / min(per)
                targets.append(f"{dim}D {shape}, detection + paper reconstruction, 1 thread: ns per "
                               f"particle 1e4..1e6 max/min = {r:.2f} ({', '.join(f'{v:.0f}' for v in per)}) "
                               f"(target <= 1.20): {verdict(r <= 1.2)}")
    for dim in (2, 3):
        for shape in ("block", "ball"):
            one = [surface.get((op, str(dim), shape, "100000", "1", "5")) for op in ops]
            two = [surface.get((op, str(dim), shape, "100000", "2", "5")) for op in ops]
            if all(one) and all(two):
                s = [o["real_time"] / t["real_time"] for o, t in zip(one, two)]
                targets.append(f"{dim}D {shape}, 1e5 particles: 2 threads / 1 thread = "
                               f"{s[0]:.2f} (detect), {s[1]:.2f} (paper), {s[2]:.2f} (high_order)")

if targets:
    print()
    print("Surface treatment, targets:")
    print()
    for t in targets:
        print(f"- {t}")
PY
