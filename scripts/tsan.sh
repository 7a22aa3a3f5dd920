#!/usr/bin/env bash
# ThreadSanitizer over the OpenMP loops: builds the program with clang-14 and LLVM's libomp
# (preset tsan, build-tsan/; GCC's libgomp is not instrumented and gives false reports) and runs
# short 2-thread runs with Archer loaded (it tells TSan about OpenMP's barriers and reductions):
# the 2D and 3D drops and collisions of cases/ with surface tension, the 3D ones coarsened, with
# options set so that every parallel loop runs (both methods, and so both densities and both
# surface deltas, the three reconstructions, the adaptive step, a short relaxation, artificial
# stress, the angular correction).
# Exit 1 on the first race.
#   bash scripts/tsan.sh [STEPS]      (default 60 steps per run: past the reordering at step 50)
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-60}
cmake --preset tsan >/dev/null
cmake --build --preset tsan --parallel "$(nproc)"
exe=build-tsan/app/meniscus
archer=/usr/lib/llvm-14/lib/libarcher.so
[ -f "$archer" ] || { echo "tsan.sh: $archer missing (libomp-14-dev)" >&2; exit 1; }
export OMP_NUM_THREADS=2 OMP_TOOL_LIBRARIES=$archer ARCHER_OPTIONS=verbose=1
# ignore_noninstrumented_modules: libomp's own (uninstrumented) synchronisation is Archer's job.
export TSAN_OPTIONS="halt_on_error=1 ignore_noninstrumented_modules=1 history_size=4"
out=$(mktemp -d "${TMPDIR:-/tmp}/meniscus-tsan.XXXXXX")

run() {
  local name=$1 case=$2
  shift 2
  local start=$SECONDS
  if ! "$exe" run "$case" --out "$out/$name" --threads 2 --quiet --set time.max_steps="$steps" \
      --set 'output.formats=[]' --set relax.capillary_times=0.01 "$@" >"$out/$name.log" 2>&1; then
    cat "$out/$name.log"
    echo "tsan.sh: $name FAILED (log kept in $out/$name.log)" >&2
    exit 1
  fi
  # Without Archer every barrier would look like a race: make sure it was loaded.
  if ! grep -q "Archer detected OpenMP application with TSan" "$out/$name.log"; then
    cat "$out/$name.log"
    echo "tsan.sh: Archer was not loaded in $name" >&2
    exit 1
  fi
  echo "tsan.sh: $name: no race ($((SECONDS - start)) s)"
}

run oscillating_drop_2d cases/oscillating_drop_2d.toml
run square_drop_2d cases/square_drop_2d.toml --set method=zhang2010
run collision_off_center_2d cases/collision_off_center_2d.toml --set surface.reconstruction=high_order \
  --set time.step_control=adaptive
run oscillating_drop_3d cases/oscillating_drop_3d.toml --set discretization.spacing=4.0e-4
run collision_head_on_3d cases/collision_head_on_3d.toml --set discretization.spacing=6.0e-4
run cube_drop_3d cases/cube_drop_3d.toml --set discretization.spacing=5.0e-4 \
  --set surface.reconstruction=high_order
rm -rf "$out"
