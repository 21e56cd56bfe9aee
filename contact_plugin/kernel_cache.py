"""numba's on-disk cache keyed by the package's layouts, so a changed layout never runs stale code.

numba compiles a kernel's globals as constants: every ``IntEnum`` slot (``GeometryOut``,
``WheelOut``, ``PairSlot``, ``ContactParam``, ...) and every module-level constant
(``PAIR_STRIDE``, ``N_CONTACT``, ...) is frozen into the machine code. Its cache (``cache=True``)
is invalidated only when the kernel's OWN source file changes, so a layout changed in another
module (``pairs.PairSlot`` read by ``native.pairs_passive_nb``) would load the old machine code
and read the wrong slots, silently. Here the cache index key of every cached kernel of
``contact_plugin`` also holds ``layout_hash()``: a digest of the source text of every ``IntEnum``
class and every module-level UPPER_CASE assignment in the package (read with ``ast``, without
importing anything; docstrings and comments are not part of it). A change to any of them gives
new keys, so every kernel compiles again once; going back to a former layout finds its entries.

``njit(...)`` is numba's, with ``cache=True`` meaning this cache. ``cached_cfunc(signature)``
compiles a ``cfunc`` through the same cache (numba's own ``cfunc(cache=True)`` keyed the same
way); a closure's captured values are part of numba's key already.

The hash covers the package's layouts, not the code of a kernel's callees in other files (a
limit numba has for every cached kernel that calls another: clear ``__pycache__`` after
editing a callee's code).
"""

from __future__ import annotations

import ast
import hashlib
import os
import sys
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import numba
from numba.core import sigutils
from numba.core.caching import FunctionCache
from numba.core.ccallback import CFunc

PACKAGE = Path(__file__).resolve().parent


def _is_int_enum(node: ast.ClassDef) -> bool:
    names = {b.id if isinstance(b, ast.Name) else getattr(b, "attr", "") for b in node.bases}
    return bool(names & {"IntEnum", "IntFlag"})


def _constant_names(node: ast.stmt) -> list[str]:
    targets: list[ast.expr] = []
    if isinstance(node, ast.Assign):
        targets = list(node.targets)
    elif isinstance(node, ast.AnnAssign) and node.value is not None:
        targets = [node.target]
    return [t.id for t in targets if isinstance(t, ast.Name) and t.id.lstrip("_").isupper()]


def layout_items(root: Path = PACKAGE) -> list[str]:
    """Every ``IntEnum`` class and module-level UPPER_CASE assignment under ``root``, as
    ``"module: source"`` lines (``ast.unparse``: no comments, no docstrings)."""
    items = []
    for path in sorted(root.rglob("*.py")):
        module = path.relative_to(root).with_suffix("").as_posix()
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.ClassDef) and _is_int_enum(node):
                body = [s for s in node.body if not isinstance(s, ast.Expr)]
                items.append(f"{module}: class {node.name}: " + "; ".join(map(ast.unparse, body)))
            elif _constant_names(node):
                items.append(f"{module}: {ast.unparse(node)}")
    return items


def _source_digest(root: Path) -> str:
    """A digest of the raw text of every ``.py`` file under ``root`` (names and contents)."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


MEMO_NAME = "layout_hash.txt"  # in the package's __pycache__: "<source digest> <layout hash>"


@cache
def layout_hash(root: Path = PACKAGE) -> str:
    """The digest of ``layout_items(root)`` (computed once per process).

    Parsing every module is the slow part, so the result is kept in ``__pycache__/MEMO_NAME``
    beside the source digest it was computed from; a process whose sources have the same
    digest reads it back (any edit, even a comment, computes it again). An unwritable folder
    only costs the parse.
    """
    source = _source_digest(root)
    memo = root / "__pycache__" / MEMO_NAME
    try:
        saved_source, saved_hash = memo.read_text(encoding="ascii").split()
        if saved_source == source and len(saved_hash) == 64:
            return saved_hash
    except (OSError, ValueError):
        pass
    value = hashlib.sha256("\n".join(layout_items(root)).encode()).hexdigest()
    try:
        memo.parent.mkdir(exist_ok=True)
        scratch = memo.with_suffix(f".{os.getpid()}.tmp")
        scratch.write_text(f"{source} {value}\n", encoding="ascii")
        scratch.replace(memo)
    except OSError:
        pass
    return value


COMPILING_NOTICE = (
    "contact_plugin: compiling the contact kernels for this machine (once after an install or "
    "an update; later processes load them from the cache)"
)
_told: list[bool] = []


def _tell_compiling() -> None:
    """Say once per process, on standard error when it is a terminal (a user waiting at a
    prompt; captured or piped output stays as it was), that kernels are being compiled."""
    if not _told:
        _told.append(True)
        if sys.stderr is not None and sys.stderr.isatty():
            print(COMPILING_NOTICE, file=sys.stderr, flush=True)


class LayoutKeyedCache(FunctionCache):
    """numba's function cache, its index key extended by ``layout_hash()``; a miss (the
    kernel is about to be compiled) says so once per process at a terminal
    (``COMPILING_NOTICE``)."""

    def _index_key(self, sig: Any, codegen: Any) -> tuple[Any, ...]:
        return (*super()._index_key(sig, codegen), layout_hash())

    def load_overload(self, sig: Any, target_context: Any) -> Any:
        loaded = super().load_overload(sig, target_context)
        if loaded is None:
            _tell_compiling()
        return loaded


def njit(*args: Any, **options: Any) -> Any:
    """``numba.njit``; with ``cache=True``, cached under ``layout_hash()`` (module docstring)."""
    cached = bool(options.pop("cache", False))

    def decorate(function: Callable[..., Any]) -> Any:
        dispatcher = numba.njit(**options)(function)
        if cached:
            dispatcher._cache = LayoutKeyedCache(dispatcher.py_func)
        return dispatcher

    if args and callable(args[0]) and len(args) == 1:
        return decorate(args[0])
    if args:
        raise TypeError("njit: pass options by keyword (njit(cache=True, ...))")
    return decorate


def cached_cfunc(signature: Any, **options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.cfunc(signature)`` compiled through ``LayoutKeyedCache`` (loaded from disk when
    a former process compiled the same function, captured values and layouts)."""

    def decorate(function: Callable[..., Any]) -> Any:
        sig = sigutils.normalize_signature(signature)
        compiled = CFunc(function, sig, locals={}, options=options)
        compiled._cache = LayoutKeyedCache(function)  # type: ignore[attr-defined]
        compiled.compile()
        return compiled

    return decorate


__all__ = ["LayoutKeyedCache", "cached_cfunc", "layout_hash", "layout_items", "njit"]
