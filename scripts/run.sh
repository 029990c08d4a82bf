#!/usr/bin/env bash
# The main job on its embedded default: installs what is missing, builds, and meta-trains PEARL
# on the dense point robot (results/presets/quickstart.json, about 2 minutes on one core), then
# prints the test-task returns by trajectory index. Extra arguments are key=value overrides.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# Each call replaces the quickstart's own folder (runs/quickstart); a run_dir=... of yours is
# never replaced (ocean train refuses a folder that holds a run).
overwrite=(--overwrite)
for a in "$@"; do [[ "$a" == run_dir=* ]] && overwrite=(); done
./build/bench/ocean train results/presets/quickstart.json "$@" "${overwrite[@]}"
