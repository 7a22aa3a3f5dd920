#!/usr/bin/env bash
# The default test suite (ctest, without the label "validation", as scripts/test.sh) built with
# AddressSanitizer and UndefinedBehaviorSanitizer (GCC, preset asan, build-asan/). Any report
# (memory error, leak, undefined behaviour, also in a `meniscus` child of the CLI tests) aborts
# that program, so its test fails. Leaks: only fontconfig's are suppressed (scripts/lsan.supp).
# Left out, as too slow under the sanitizers (2-9 min each on 2 cores; the CI budget is 90 min,
# and the suite took 20 min with them, 11 without): the long physics runs below, which repeat
# the time step that the short conservation, surface-force and static-drop tests run here too.
#   DropDynamics.ModeTwoFrequency*            one period or more of an oscillating drop, 2D and 3D
#   DropDynamics.PaperOscillatingDrop798*     one period of the paper's 798-particle drop
#   DropDynamics.ViscousDropDampsAsTheExactTheory2d  two 30 ms runs of that drop
#   DropDynamics.StaticDropHoldsTheLaplacePressure3d
#   EnergyBudget.SurfaceForceDoesNoMoreWorkThanTheMergerReleases3d
#   bash scripts/sanitize.sh [ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset asan >/dev/null
cmake --build --preset asan --parallel "$(nproc)"
slow='^(DropDynamics\.(ModeTwoFrequency|PaperOscillatingDrop798|ViscousDropDampsAsTheExactTheory2d'
slow+='|StaticDropHoldsTheLaplacePressure3d)'
slow+='|EnergyBudget\.SurfaceForceDoesNoMoreWorkThanTheMergerReleases3d)'
# abort_on_error: a report ends the program with SIGABRT, which no test mistakes for one of the
# exit codes (1-5) that the CLI tests expect of their children.
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:print_stacktrace=1:strict_string_checks=1:check_initialization_order=1
export UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0
cd build-asan
ctest --output-on-failure --parallel "$(nproc)" --label-exclude validation --timeout 1800 \
  --exclude-regex "$slow" "$@"
