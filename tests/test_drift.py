"""Docs and docstrings name only what exists: every dotted name ``wheelset_mj.<module>`` or
``contact_plugin.<module>.<name>`` in the package, the tests, the scripts and the docs
resolves to a module of the tree and a name defined in it, and every path ``models/...``,
``scripts/...``, ``docs/...`` (and the packages' own) names a file or folder of the tree.
CHANGELOG.md is history (it names what was removed) and is not read. Static: nothing is
imported."""

from __future__ import annotations

import re
from pathlib import Path

from tests.paths import ROOT

# a name followed by "/" is an identifier, not a module (a JSON schema's "wheelset_mj.simulate/1")
DOTTED = re.compile(r"(?<![\w.])((?:wheelset_mj|contact_plugin)(?:\.[A-Za-z_]\w*)+)(?!\w*/)")
PATH = re.compile(
    r"(?<![\w/.])((?:models|scripts|docs|scenarios|wheelset_mj|contact_plugin)/[\w./-]*\w)(?![\w*<{])"
)  # not examples/: the tests also name files of other projects' examples folders
# the installed names of models/ and scenarios/ (pyproject's package-dir)
ALIASES = {"wheelset_mj.data", "wheelset_mj.scenarios"}
HISTORY = {"CHANGELOG.md"}


def _sources() -> list[Path]:
    folders = ("wheelset_mj", "contact_plugin", "tests", "scripts", "docs", "models", "examples")
    found = [ROOT / "README.md", ROOT / "pyproject.toml"]
    for folder in folders:
        found += [
            p
            for p in (ROOT / folder).rglob("*")
            if p.suffix in (".py", ".md", ".toml") and p.name not in HISTORY
        ]
    return found


def _module_file(parts: list[str]) -> Path | None:
    base = ROOT.joinpath(*parts)
    for candidate in (base / "__init__.py", base.with_suffix(".py")):
        if candidate.is_file():
            return candidate
    return None


def _defines(module: Path, name: str) -> bool:
    if name.startswith("__") or (module.parent / name).exists():
        return True
    text = module.read_text(encoding="utf-8")
    pattern = (
        rf"^\s*(?:async def|def|class)\s+{name}\b|\b{name}\s*[:=]|[\"']{name}[\"']"
        rf"|import .*\b{name}\b"
    )
    return re.search(pattern, text, re.M) is not None


def _unresolved(dotted: str) -> str | None:
    parts = dotted.split(".")
    if any(dotted == a or dotted.startswith(a + ".") for a in ALIASES):
        return None
    k = len(parts)
    while k > 0 and _module_file(parts[:k]) is None:
        k -= 1
    if k == 0:
        return "no such module"
    module = _module_file(parts[:k])
    assert module is not None
    if k < len(parts) and not _defines(module, parts[k]):
        return f"{parts[k]} is not defined in {module.relative_to(ROOT)}"
    return None


def test_dotted_names_in_docs_and_docstrings_exist():
    missing = set()
    for source in _sources():
        for match in DOTTED.finditer(source.read_text(encoding="utf-8", errors="replace")):
            why = _unresolved(match.group(1))
            if why is not None:
                missing.add(f"{source.relative_to(ROOT)}: {match.group(1)}: {why}")
    assert not missing, "\n".join(sorted(missing))


def test_paths_in_docs_and_docstrings_exist():
    missing = set()
    for source in _sources():
        for match in PATH.finditer(source.read_text(encoding="utf-8", errors="replace")):
            path = match.group(1)
            if not (ROOT / path).exists() and not (ROOT / f"{path}.py").exists():
                missing.add(f"{source.relative_to(ROOT)}: {path}")
    assert not missing, "\n".join(sorted(missing))
