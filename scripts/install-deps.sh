#!/usr/bin/env bash
# Installs every Debian 12 package Meniscus needs to build, test and benchmark.
# zlib: the checkpoints' checksum. clang-14 and its runtimes (libFuzzer, sanitizers, libomp with Archer, llvm-symbolizer): the
# ThreadSanitizer and fuzz builds (scripts/tsan.sh, scripts/fuzz.sh).
# Run as root (or with sudo) on a fresh machine; safe to run again.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends \
  build-essential g++-12 cmake ninja-build git pkg-config ca-certificates \
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev libcairo2-dev \
  libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev python3 \
  zlib1g-dev clang-14 libclang-rt-14-dev libomp-14-dev llvm-14
