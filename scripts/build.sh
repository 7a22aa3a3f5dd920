#!/usr/bin/env bash
# Configures and builds Meniscus (Release, tuned for this machine's CPU) into build/.
# Usage: scripts/build.sh [extra cmake args]; -DMENISCUS_NATIVE=OFF for a portable binary.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMENISCUS_NATIVE=ON "$@"
cmake --build build --parallel "$(nproc)"
