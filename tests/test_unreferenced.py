"""No public function or class that nothing names (``scripts/unreferenced.py``): dead code is
removed, not kept. The one exception is a name of ``contact_plugin``'s face kept for its users."""

from __future__ import annotations

import importlib.util

import pytest

from tests.paths import ROOT

FACE_ONLY = {"contact_plugin/component/pairs.py: pair_warm_starts"}  # user API: warm starts


@pytest.mark.slow  # reads and parses the whole tree: ~3 s on this machine
def test_every_public_function_is_referenced():
    spec = importlib.util.spec_from_file_location(
        "unreferenced", ROOT / "scripts" / "unreferenced.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert set(module.unreferenced()) <= FACE_ONLY
