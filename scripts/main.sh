#!/usr/bin/env bash
# Set up the environment, then run the main job (the paper's Tables 1-4 comparison for now).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_env.sh
.venv/bin/wheelset-mj tables "$@"
