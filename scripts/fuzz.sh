#!/usr/bin/env bash
# Builds the libFuzzer targets (preset fuzz: clang-14, ASan + UBSan, build-fuzz/) and runs each
# for SECONDS (default 60), both at once (one core each), on a working copy of its corpus:
#   case_fuzzer        the case reader and validator, and the resolved-case round trip; seeds:
#                      cases/*.toml, alone and with --set overrides; dictionary:
#                      fuzz/case_fuzzer.dict + the keys and values of `meniscus keys`
#   checkpoint_fuzzer  the checkpoint reader (checksum repaired first) and the store restore;
#                      seeds: checkpoints of a tiny 2D and 3D run of the fuzz build's meniscus
# Exit 1 if a target crashed (or leaked, or timed out); the input that did it is printed and its
# folder kept. Reproduce with: build-fuzz/fuzz/<target> <input>.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --parallel "$(nproc)"
exe=build-fuzz/app/meniscus
work=$(mktemp -d "${TMPDIR:-/tmp}/meniscus-fuzz.XXXXXX")
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_leaks=1

# ---- case_fuzzer: the shipped cases as seeds; key names and string values from the key table
mkdir -p "$work/case/corpus"
for f in cases/*.toml; do
  cp "$f" "$work/case/corpus/"
  # and with a few overrides after the "%%" line
  { cat "$f"; printf '%s\n' '%%' 'fluid.surface_tension=1.0' 'body[0].velocity=[0.5, 0]' \
      'body.0.fill=lattice' "output.formats=[]" 'surface.model = none'; } \
    >"$work/case/corpus/$(basename "$f" .toml)-set.txt"
done
{
  cat fuzz/case_fuzzer.dict
  "$exe" keys | python3 -c '
import re, sys
words = set()
for line in sys.stdin:
    m = re.match(r"(\w+)(\[i\])?(?:\.(\w+))?: [^;]*(.*)", line)
    if not m:
        continue
    table, body, name, rest = m.groups()
    if body:
        words |= {name, "[[body]]", f"body[0].{name}="}
    elif name:
        words |= {name, f"[{table}]", f"{table}.{name}="}
    else:
        words |= {table, f"{table}="}
    for values in re.findall(r"one of ([\w, ]+)|; (\w+) or (\w+)", rest):
        words |= {f"\"{w}\"" for w in re.split(r"[ ,]+", " ".join(values)) if re.fullmatch(r"[a-z]\w*", w)}
for w in sorted(words):
    print("\"" + w.replace("\"", "\\\"") + "\"")
'
} >"$work/case/dict"

# ---- checkpoint_fuzzer: checkpoints written by short runs of a 2D and a 3D drop of a few dozen
# particles (a few kB each, so that the fuzzer mutates them quickly)
mkdir -p "$work/checkpoint/corpus"
cat >"$work/tiny_2d.toml" <<'TOML'
name = "tiny_2d"
dimension = 2
[fluid]
density = 1000.0
sound_speed = 20.0
surface_tension = 2.5
[discretization]
spacing = 1.0e-3
[time]
end = 1.0e-3
[[body]]
shape = "circle"
center = [0.0, 0.0]
radius = 3.5e-3
velocity = [0.1, 0.0]
[output]
formats = []
TOML
sed -e 's/tiny_2d/tiny_3d/; s/dimension = 2/dimension = 3/; s/"circle"/"sphere"/' \
  -e 's/\[0.0, 0.0\]/[0.0, 0.0, 0.0]/; s/\[0.1, 0.0\]/[0.1, 0.0, 0.0]/; s/3.5e-3/2.5e-3/' \
  "$work/tiny_2d.toml" >"$work/tiny_3d.toml"
for dim in 2 3; do
  # The program is built with ASan + UBSan too: a failure here is a finding as well.
  if ! "$exe" run "$work/tiny_${dim}d.toml" --out "$work/run_${dim}d" --threads 1 --quiet \
      --set time.max_steps=6 --set output.checkpoint_every=1e-9 --set output.checkpoint_keep=3 \
      >"$work/run_${dim}d.log" 2>&1; then
    cat "$work/run_${dim}d.log" >&2
    echo "fuzz.sh: the ${dim}D seed run failed (log: $work/run_${dim}d.log)" >&2
    exit 1
  fi
  # Whatever the files are called: every file of the run that starts with the magic line.
  find "$work/run_${dim}d" -type f 2>/dev/null | while read -r f; do
    if cmp -s -n 20 "$f" <(printf 'MENISCUS-CHECKPOINT\n'); then
      cp "$f" "$work/checkpoint/corpus/${dim}d_$(basename "$f")"
    fi
  done
done
if [ -z "$(ls -A "$work/checkpoint/corpus")" ]; then
  echo "fuzz.sh: warning: the runs wrote no checkpoint (output.checkpoint_every); seeding" \
    "checkpoint_fuzzer with a minimal file instead" >&2
  python3 - "$work/checkpoint/corpus/minimal" <<'PY'
import struct, sys, zlib
header = b'{"particles":0,"owned":0}'
body = b"MENISCUS-CHECKPOINT\n" + struct.pack("<IQ", 1, len(header)) + header + struct.pack("<I", 0)
open(sys.argv[1], "wb").write(body + struct.pack("<Q", zlib.crc32(body)))
PY
fi

# ---- run both at once; libFuzzer writes crash-*, leak-*, timeout-*, oom-* into its folder
pids=()
for target in case checkpoint; do
  dict=$work/case/dict
  [ "$target" = checkpoint ] && dict=fuzz/checkpoint_fuzzer.dict
  build-fuzz/fuzz/${target}_fuzzer "$work/$target/corpus" -dict="$dict" \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$work/$target/" >"$work/$target/log.txt" 2>&1 &
  pids+=($!)
done
status=0
for k in 0 1; do
  target=$([ "$k" = 0 ] && echo case || echo checkpoint)
  if wait "${pids[$k]}"; then
    echo "== ${target}_fuzzer: no crash in ${seconds} s"
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|INFO: .*corpus)" "$work/$target/log.txt" | tail -4 || true
  else
    status=1
    echo "== ${target}_fuzzer FAILED; log: $work/$target/log.txt"
    grep -E -A 30 "ERROR|runtime error|round trip|deadly signal|Test unit written" "$work/$target/log.txt" | head -60 || true
    find "$work/$target" -maxdepth 1 -type f -name '*-*' ! -name log.txt -printf \
      "input: %p\nreproduce: build-fuzz/fuzz/${target}_fuzzer %p\n"
  fi
done
if [ "$status" = 0 ]; then rm -rf "$work"; else echo "fuzz.sh: kept $work"; fi
exit "$status"
