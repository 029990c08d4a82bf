#!/usr/bin/env bash
# The main job on its embedded default: installs what is missing, builds, and runs it.
# For now: the neural-network core benchmark with its summary table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/bench/bench_nn --benchmark_min_time=0.2 "$@"
