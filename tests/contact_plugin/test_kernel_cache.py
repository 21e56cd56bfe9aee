"""numba's cache keyed by the package's layouts (``contact_plugin.kernel_cache``): a changed
layout never runs stale machine code, and the native callback loads from the cache."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from contact_plugin.kernel_cache import code_hash, code_items

ROOT = Path(__file__).resolve().parents[2]
EXACT = "geometry/exact.py"
VX, VY = "    VX = 25  #", "    VY = 26  #"

# creepage_kernel (geometry/creepage.py) writes GeometryOut.VX/VY/SPIN, a layout of
# geometry/exact.py: a cached kernel that freezes a layout of ANOTHER file
SCRIPT = """
import json, sys
import numpy as np
import contact_plugin.kernel_cache as kc
from numba.core.caching import FunctionCache
if sys.argv[1] == "stock":  # numba's own key, without the layout hash
    kc.CodeKeyedCache._index_key = FunctionCache._index_key
from contact_plugin.geometry.creepage import creepage_kernel
from contact_plugin.geometry.exact import N_GEOM, N_OUT, GeometryOut, GeometryParam
out = np.zeros(N_OUT)
out[GeometryOut.TX], out[GeometryOut.TY + 1], out[GeometryOut.N + 2] = 1.0, 1.0, 1.0
pq = (0.0, -0.75, -0.46)
out[GeometryOut.P : GeometryOut.P + 3] = out[GeometryOut.Q : GeometryOut.Q + 3] = pq
gp = np.zeros(N_GEOM)
gp[GeometryParam.R0] = 0.46
speed = 30.0
centre, linvel = np.zeros(3), np.array([0.0, 0.3, 0.0])
angvel = np.array([0.0, speed / 0.46 * 1.001, 0.02])
creepage_kernel(centre, linvel, angvel, gp, speed, out)
print(json.dumps({n: float(out[GeometryOut[n]]) for n in ("VX", "VY", "SPIN")}))
"""


def _copy(tmp_path: Path) -> Path:
    target = tmp_path / "pkg" / "contact_plugin"
    shutil.copytree(ROOT / "contact_plugin", target, ignore=shutil.ignore_patterns("__pycache__"))
    return target


def test_the_hash_follows_layouts_and_not_docstrings_or_comments(tmp_path):
    package = _copy(tmp_path)
    base = code_items(package)
    assert any("class GeometryOut" in item and "VX = 25" in item for item in base)
    assert any("PAIR_STRIDE = " in item for item in base)
    exact = package / EXACT
    text = exact.read_text()
    exact.write_text(text.replace("# longitudinal creepage [-]", "# another comment"))
    assert code_items(package) == base
    exact.write_text(text.replace(VX, "    VX = 26  #").replace(VY, "    VY = 25  #"))
    assert code_items(package) != base


def test_every_cached_kernel_keys_on_the_code_hash():
    from numba.core.registry import cpu_target

    from contact_plugin.component.native import pairs_passive_nb
    from contact_plugin.kernel_cache import CodeKeyedCache

    assert isinstance(pairs_passive_nb._cache, CodeKeyedCache)
    key = pairs_passive_nb._cache._index_key((), cpu_target.target_context.codegen())
    assert key[-1] == code_hash() and len(code_hash()) == 64


def _run(package: Path, mode: str) -> dict[str, float]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CACHE")}
    env["PYTHONPATH"] = str(package.parent)
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, mode], env=env, cwd=package.parent, capture_output=True,
        text=True, timeout=600, check=True,
    )  # fmt: skip
    return json.loads(out.stdout)


@pytest.mark.slow
def test_a_changed_layout_runs_the_new_layout_without_clearing_any_cache(tmp_path):
    """VX and VY of GeometryOut swapped in a temporary copy of the package, its numba cache
    kept: the kernel (in another file) compiles again and writes the new slots, so every value
    read by name is unchanged. numba's own key (``stock``) loads the stale machine code, which
    writes the old slots: the values come back swapped. This shows the test can fail."""
    package = _copy(tmp_path)
    before = _run(package, "layout")
    assert _run(package, "stock") == before
    assert before["VX"] != before["VY"]
    exact = package / EXACT
    exact.write_text(exact.read_text().replace(VX, "    VX = 26  #").replace(VY, "    VY = 25  #"))
    assert list((package / "geometry" / "__pycache__").glob("creepage.creepage_kernel*"))
    assert _run(package, "layout") == before
    stale = _run(package, "stock")
    assert (stale["VX"], stale["VY"]) == (before["VY"], before["VX"])


def test_the_code_hash_is_kept_beside_its_source_digest(tmp_path):
    """The memo in ``__pycache__`` is read back while the sources are unchanged, and any edit
    of a layout gives the new hash (the memo's digest no longer matches)."""
    from contact_plugin.kernel_cache import MEMO_NAME

    package = _copy(tmp_path)
    first = code_hash.__wrapped__(package)
    memo = package / "__pycache__" / MEMO_NAME
    assert memo.read_text().split()[1] == first
    memo.write_text(memo.read_text().split()[0] + " " + "0" * 64 + "\n")
    assert code_hash.__wrapped__(package) == "0" * 64  # read back, not parsed again
    exact = package / EXACT
    exact.write_text(exact.read_text().replace(VX, "    VX = 26  #").replace(VY, "    VY = 25  #"))
    changed = code_hash.__wrapped__(package)
    assert changed not in (first, "0" * 64)
    assert changed == hashlib.sha256("\n".join(code_items(package)).encode()).hexdigest()


def _run_at_a_terminal(package: Path) -> tuple[str, str]:
    """(stdout, stderr) of SCRIPT with its standard error on a pseudo-terminal."""
    import pty

    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CACHE")}
    env["PYTHONPATH"] = str(package.parent)
    leader, follower = pty.openpty()
    try:
        done = subprocess.run(
            [sys.executable, "-c", SCRIPT, "layout"], env=env, cwd=package.parent,
            stdout=subprocess.PIPE, stderr=follower, text=True, timeout=600, check=True,
        )  # fmt: skip
        os.close(follower)
        follower = -1
        chunks = []
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:  # the terminal's other end is closed: all read
                break
            if not chunk:
                break
            chunks.append(chunk)
    finally:
        os.close(leader)
        if follower >= 0:
            os.close(follower)
    return done.stdout, b"".join(chunks).decode()


@pytest.mark.slow
def test_a_compile_says_so_once_at_a_terminal_and_a_cache_hit_says_nothing(tmp_path):
    """A fresh copy of the package (no cache) compiles ``creepage_kernel`` and its callees:
    at a terminal the notice is printed once on standard error; the next process loads them
    silently; with standard error captured (not a terminal) nothing is added to it."""
    from contact_plugin.kernel_cache import COMPILING_NOTICE

    package = _copy(tmp_path)
    first_out, first_err = _run_at_a_terminal(package)
    second_out, second_err = _run_at_a_terminal(package)
    assert first_err.count(COMPILING_NOTICE) == 1
    assert COMPILING_NOTICE not in second_err
    assert first_out == second_out
    captured = _copy(tmp_path / "again")
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CACHE")}
    env["PYTHONPATH"] = str(captured.parent)
    piped = subprocess.run(
        [sys.executable, "-c", SCRIPT, "layout"], env=env, cwd=captured.parent,
        capture_output=True, text=True, timeout=600, check=True,
    )  # fmt: skip
    assert COMPILING_NOTICE not in piped.stderr and piped.stdout == first_out


def test_the_hash_follows_code_and_not_docstrings(tmp_path):
    """A docstring edit keeps the items; a changed statement in a function (a callee's code,
    no layout touched) changes them."""
    package = _copy(tmp_path)
    base = code_items(package)
    hertz = package / "mechanics" / "hertz.py"
    text = hertz.read_text()
    marker = '"""Numba twin of ``hertz_normal_force``'
    assert marker in text
    hertz.write_text(
        text.replace(marker, '"""Numba twin (edited docstring) of ``hertz_normal_force``')
    )
    assert code_items(package) == base
    body = "    return hertz_constant * approach * root, 1.5 * hertz_constant * root"
    assert body in text
    hertz.write_text(text.replace(body, body.replace("1.5 *", "1.25 *")))
    changed = code_items(package)
    assert changed != base
    assert [i for i in changed if i not in base] == [
        i for i in changed if i.startswith("mechanics/hertz: code ")
    ]


@pytest.mark.skipif(sys.platform == "win32", reason="no flock: each process compiles")
def test_a_kernel_compiled_elsewhere_is_waited_for_then_its_lock_is_taken(tmp_path, monkeypatch):
    """The compile lock (``kernel_cache._acquire``): while another holder has the lock file
    (an own open file description stands for a second process: flock locks conflict between
    descriptions), taking it waits and gives up after ``LOCK_TIMEOUT``; once that holder is
    gone it is taken at once, and ``_release`` frees it for the next one."""
    import fcntl
    import time

    from contact_plugin import kernel_cache as kc

    monkeypatch.setattr(kc, "LOCK_TIMEOUT", 0.3)
    path = str(tmp_path / "index" / "kernel.nbi.lock")
    assert kc._acquire(path)  # nobody holds it: taken (its folder made)
    kc._release(path)
    other = os.open(path, os.O_RDWR)
    fcntl.flock(other, fcntl.LOCK_EX)
    start = time.monotonic()
    assert not kc._acquire(path)  # held elsewhere: waited LOCK_TIMEOUT, then gave up
    assert time.monotonic() - start >= 0.3
    assert path not in kc._held
    os.close(other)  # the other holder is gone
    assert kc._acquire(path)
    assert not kc._acquire(path)  # already held by this process: not taken twice
    kc._release(path)
    assert path not in kc._held
    again = os.open(path, os.O_RDWR)
    fcntl.flock(again, fcntl.LOCK_EX | fcntl.LOCK_NB)  # free: raises if still held
    os.close(again)
