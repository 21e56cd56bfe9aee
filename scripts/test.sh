#!/usr/bin/env bash
# Set up the environment, then lint, check the format, type-check, check the layering, run the
# test suite in two tiers on two processes (pytest-xdist), and check the installed wheel.
#
# Tiers: the fast tier (-m "not slow", a developer's loop) first, so a plain mistake fails in
# minutes; then the slow tier (report studies, speed sweeps, long simulations, spawned
# processes). Together they are every test. Each tier logs its 25 slowest tests. A tier that
# collects nothing (pytest's exit code 5) fails: a marker typo must not pass silently.
# --dist loadgroup keeps each xdist_group on one worker (the report's studies, computed once:
# tests/wheelset_mj/output/report/conftest.py).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_env.sh
.venv/bin/ruff check wheelset_mj contact_plugin tests scripts
.venv/bin/ruff format --check wheelset_mj contact_plugin tests scripts
.venv/bin/mypy
.venv/bin/lint-imports
bash scripts/build_api_docs.sh build/api   # the API reference from the docstrings (~25 s)

run_tier() {
    local name=$1 marker=$2 code=0
    echo "test.sh: the $name tier (-m \"$marker\")"
    .venv/bin/python -m pytest -n 2 --dist loadgroup --durations=25 -m "$marker" || code=$?
    if [ "$code" -eq 5 ]; then
        echo "test.sh: the $name tier collected no tests (pytest exit code 5)" >&2
        exit 1
    fi
    if [ "$code" -ne 0 ]; then
        exit "$code"
    fi
}
run_tier fast "not slow and not benchmark"
run_tier slow "slow and not benchmark"
bash scripts/check_wheel.sh
