#!/usr/bin/env bash
# Installs the packages, builds, and runs the whole default test suite (ctest). The long
# validation runs carry the ctest label "validation" and are left out here: scripts/validate.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --label-exclude validation --timeout 900
