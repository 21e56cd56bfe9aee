"""``wheelset-mj COMMAND --help`` from a cache, so that it is as quick as ``--version``.

A command's full parser needs its module; building it imports neither numba, scipy nor mujoco
(the Enums its choices come from live in numba-free modules, ``contact_plugin.mechanics.
law_names`` and ``contact_plugin.geometry.models``; a command imports its model stack when it
runs; tests/wheelset_mj/test_cli_lazy.py holds this), so a first ``COMMAND --help`` takes about
0.2-0.4 s. The help text depends only on the installed code and the terminal's width, so the
first ``COMMAND --help`` also keeps the text in ``$XDG_CACHE_HOME/wheelset_mj/help`` (default
``~/.cache``); later calls print the kept text without importing the command. The key is the
package version, a digest of every source file's size and modification time (``wheelset_mj``
and ``contact_plugin``: an edit or a reinstall makes a new key) and the width.
``WHEELSET_MJ_NO_HELP_CACHE=1`` turns the cache off; a cache that cannot be written is skipped.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
from collections.abc import Callable
from pathlib import Path

HELP_FLAGS = ("-h", "--help")


def help_request(words: list[str]) -> str | None:
    """The command of ``words`` when they are exactly ``COMMAND --help`` (or ``-h``)."""
    if len(words) == 2 and words[1] in HELP_FLAGS and not words[0].startswith("-"):
        return words[0]
    return None


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "wheelset_mj" / "help"


def _source_digest() -> str:
    """A digest of every source file's path, size and modification time."""
    import contact_plugin
    import wheelset_mj

    h = hashlib.sha256()
    for package in (wheelset_mj, contact_plugin):
        root = Path(str(package.__file__)).parent
        for folder, dirs, files in os.walk(root):
            dirs[:] = sorted(d for d in dirs if d != "__pycache__")
            for name in sorted(files):
                if name.endswith((".py", ".toml")):
                    st = os.stat(os.path.join(folder, name))
                    h.update(f"{folder}/{name}:{st.st_size}:{st.st_mtime_ns};".encode())
    return h.hexdigest()[:24]


def cache_path(command: str, version: str) -> Path:
    """Where the help of ``command`` is kept for this code and this terminal width."""
    width = shutil.get_terminal_size().columns
    key = hashlib.sha256(f"{version}|{_source_digest()}|{width}".encode()).hexdigest()[:24]
    safe = "".join(c for c in command if c.isalnum() or c in "-_")
    return _cache_dir() / key / f"{safe}.txt"


def cached_help(command: str, version: str, build: Callable[[], str | None]) -> bool:
    """Print the help of ``command``: the kept text, else ``build()``'s (kept for next time).
    False when the cache is off or ``build`` knows no such command (argparse answers then)."""
    if os.environ.get("WHEELSET_MJ_NO_HELP_CACHE"):
        return False
    path = cache_path(command, version)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError:
        built = build()
        if built is None:
            return False
        text = built
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            temp = path.with_name(f".{path.name}.{os.getpid()}")
            temp.write_text(text, encoding="utf-8")
            os.replace(temp, path)
        except OSError:
            pass  # a read-only home: the help is printed, not kept
    sys.stdout.write(text)
    sys.stdout.flush()
    return True


__all__ = ["cache_path", "cached_help", "help_request"]
