#!/usr/bin/env bash
# Build the wheel, install it (not editable) into a fresh venv outside the checkout, and run the
# package from there: `wheelset-mj params`, a short `simulate --json`, and the README's Python
# examples. Users have no checkout; the data shipped in the wheel must be enough.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
.venv/bin/python -m pip wheel --quiet --no-deps --wheel-dir "$work/dist" .
python3 -m venv "$work/venv"
"$work/venv/bin/python" -m pip install --quiet "$work"/dist/*.whl
cd "$work"
"$work/venv/bin/wheelset-mj" --version
"$work/venv/bin/wheelset-mj" params > params.json
"$work/venv/bin/wheelset-mj" simulate --duration 0.2 --json > simulate.json
"$work/venv/bin/wheelset-mj" params --list --json > shipped.json      # scenarios ship too
"$work/venv/bin/wheelset-mj" simulate hunting_rollers --duration 0.05 --json > by_name.json
"$work/venv/bin/python" -c "from wheelset_mj.output.json_schema import schema_path; assert schema_path().is_file()"
cp "$repo/examples/wheel_on_roller.py" "$work/mine.py"   # contact_plugin in a model of its own
"$work/venv/bin/python" "$work/mine.py" > wheel_on_roller.json
"$work/venv/bin/python" - "$repo/README.md" <<'PY'
import json, re, sys
from pathlib import Path

params = json.loads(Path("params.json").read_text())
assert params["wheelset"]["rolling_radius"] > 0, params
summary = json.loads(Path("simulate.json").read_text())
assert summary["status"] == "completed", summary
shipped = json.loads(Path("shipped.json").read_text())
assert "hunting_rollers" in shipped["scenarios"] and "paper_dicone" in shipped["params"], shipped
assert json.loads(Path("by_name.json").read_text())["support"] == "rollers"
wheel = json.loads(Path("wheel_on_roller.json").read_text())
assert 0.999 < wheel["rolling_ratio"] < 1.0, wheel
blocks = re.findall(r"```python\n(.*?)```", Path(sys.argv[1]).read_text(), flags=re.S)
assert blocks, "README has no Python example"
for k, block in enumerate(blocks):
    exec(compile(block, f"README.md python block {k}", "exec"), {})
import wheelset_mj

assert "site-packages" in wheelset_mj.__file__, wheelset_mj.__file__
print(f"wheel check: {len(blocks)} README example(s) ran from {Path(wheelset_mj.__file__).parent}")
PY
