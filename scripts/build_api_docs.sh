#!/usr/bin/env bash
# The API reference, generated from the docstrings with pdoc (a dev dependency): the public
# faces `wheelset_mj` (Simulation, Result, load_params, add_wheelset, ...) and `contact_plugin`
# (the contact for any MuJoCo model), every name with its docstring, signature and source.
# Writes build/api/index.html (or the folder given); scripts/test.sh builds it, so a docstring
# that breaks the build fails CI.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/api}
MPLBACKEND=Agg .venv/bin/pdoc --docformat google --no-show-source -o "$out" wheelset_mj contact_plugin
echo "build_api_docs.sh: wrote $out/index.html"
