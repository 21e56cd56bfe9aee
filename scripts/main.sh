#!/usr/bin/env bash
# Set up the environment, then run the main job: the track-vs-rollers report in report/
# (Tables 1-4, geometry, critical speeds, hunting runs, contact patches, recordings).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_env.sh
.venv/bin/wheelset-mj compare --out report "$@"
