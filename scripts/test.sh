#!/usr/bin/env bash
# Set up the environment, then lint, type-check, check the layering and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_env.sh
.venv/bin/ruff check wheelset_mj contact_plugin tests scripts
.venv/bin/mypy
.venv/bin/lint-imports
.venv/bin/python -m pytest
