"""List the public top-level functions and classes of ``wheelset_mj`` and ``contact_plugin``
that nothing else in the repository names: not another module, a test, a script, the docs or
the README (a static, vulture-like check by name). The re-exports of a package's face
(``__init__.py``) and a module's own ``__all__`` are not uses; a name used in its own module
beyond its definition is.

Usage: python scripts/unreferenced.py   (exit 1 if any is found)
"""

from __future__ import annotations

import ast
import functools
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("wheelset_mj", "contact_plugin")
CORPUS = ("wheelset_mj", "contact_plugin", "tests", "scripts", "examples", "docs")


def definitions() -> list[tuple[Path, str]]:
    """(file, name) of every public top-level ``def`` and ``class`` of the packages."""
    found = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for node in tree.body:
                is_def = isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef)
                if is_def and not node.name.startswith("_"):
                    found.append((path, node.name))
    return found


def corpus() -> dict[Path, str]:
    texts = {ROOT / "README.md": (ROOT / "README.md").read_text(encoding="utf-8")}
    for folder in CORPUS:
        for path in (ROOT / folder).rglob("*"):
            if path.suffix in (".py", ".md", ".toml"):
                texts[path] = path.read_text(encoding="utf-8", errors="replace")
    return texts


@functools.cache
def _own_uses(path: Path) -> set[str]:
    """Names a module loads (``Name`` and ``Attribute`` nodes), outside ``__all__``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    used = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
            used.add(node.id)
        elif isinstance(node, ast.Attribute):
            used.add(node.attr)
    return used


def unreferenced() -> list[str]:
    texts = corpus()
    faces = {ROOT / package / "__init__.py" for package in PACKAGES}
    words: dict[Path, set[str]] = {
        p: set(re.findall(r"\w+", t)) for p, t in texts.items() if p not in faces
    }
    missing = []
    for path, name in definitions():
        elsewhere = any(name in w for p, w in words.items() if p != path)
        own = name in _own_uses(path)
        if not (elsewhere or own):
            missing.append(f"{path.relative_to(ROOT)}: {name}")
    return missing


def main() -> int:
    missing = unreferenced()
    for line in missing:
        print(line)
    print(f"{len(missing)} unreferenced public functions or classes", file=sys.stderr)
    return 1 if missing else 0


if __name__ == "__main__":
    raise SystemExit(main())
