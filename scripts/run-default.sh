#!/usr/bin/env bash
# Installs the packages, builds, and runs the built-in default case (the paper's 2D square drop,
# Fig 12) into results/default: ParaView files, PNG pictures, diagnostics.csv and summary.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/app/meniscus run --out results/default "$@"
echo "Open results/default/square_drop_2d.pvd in ParaView; pictures in results/default/snapshots/"
