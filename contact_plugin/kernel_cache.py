"""numba's on-disk cache keyed by the package's code, so changed code never runs stale.

numba compiles a kernel's globals as constants: every ``IntEnum`` slot (``GeometryOut``,
``WheelOut``, ``PairSlot``, ``ContactParam``, ...) and every module-level constant
(``PAIR_STRIDE``, ``N_CONTACT``, ...) is frozen into the machine code, and so is every callee
(numba inlines or links the callees' code into the caller). Its cache (``cache=True``) is
invalidated only when the kernel's OWN source file changes, so a layout or a callee changed in
another module (``pairs.PairSlot`` read by ``native.pairs_passive_nb``, a creep law called by
it) would load the old machine code, silently; after an upgrade in place the old cache files
stay beside the new sources. Here the cache index key of every cached kernel of
``contact_plugin`` also holds ``code_hash()``: a digest of ``code_items()``, the source text of
every ``IntEnum`` class and module-level UPPER_CASE assignment, and a digest of each module's
syntax tree without its docstrings (read with ``ast``, without importing anything; comments and
docstrings are not part of it). A change of code gives new keys, so every kernel compiles again
once; going back to former code finds its entries.

Parsing every module takes a moment, so the hash is kept in ``__pycache__`` beside the digest
of the raw sources it was computed from (``MEMO_NAME``), and read back while they are unchanged.

Processes that miss the same kernel at once (test workers, a sweep's workers after an
install) compile it once: ``CodeKeyedCache`` holds a lock file beside the kernel's index from
the miss to the save, and a process that waited for it loads the saved kernel.

``njit(...)`` is numba's, with ``cache=True`` meaning this cache. ``cached_cfunc(signature)``
compiles a ``cfunc`` through the same cache (numba's own ``cfunc(cache=True)`` keyed the same
way); a closure's captured values are part of numba's key already.
"""

from __future__ import annotations

import ast
import hashlib
import os
import sys
import time
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import numba
from numba.core import sigutils
from numba.core.caching import FunctionCache
from numba.core.ccallback import CFunc

try:
    import fcntl
except ImportError:  # Windows: no lock, each process compiles what it misses
    fcntl = None  # type: ignore[assignment]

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


def _without_docstrings(tree: ast.AST) -> ast.AST:
    """``tree`` with the docstring of the module and of every class and function removed."""
    scopes = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)
    for node in ast.walk(tree):
        if isinstance(node, scopes) and node.body:
            first = node.body[0]
            if (
                isinstance(first, ast.Expr)
                and isinstance(first.value, ast.Constant)
                and isinstance(first.value.value, str)
            ):
                node.body = node.body[1:] or [ast.Pass()]
    return tree


def code_items(root: Path = PACKAGE) -> list[str]:
    """Every ``IntEnum`` class and module-level UPPER_CASE assignment under ``root``, as
    ``"module: source"`` lines (``ast.unparse``: no comments, no docstrings), and per module
    ``"module: code <digest>"``, the SHA-256 of its syntax tree without docstrings."""
    items = []
    for path in sorted(root.rglob("*.py")):
        module = path.relative_to(root).with_suffix("").as_posix()
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, ast.ClassDef) and _is_int_enum(node):
                body = [s for s in node.body if not isinstance(s, ast.Expr)]
                items.append(f"{module}: class {node.name}: " + "; ".join(map(ast.unparse, body)))
            elif _constant_names(node):
                items.append(f"{module}: {ast.unparse(node)}")
        code = ast.dump(_without_docstrings(tree))
        items.append(f"{module}: code {hashlib.sha256(code.encode()).hexdigest()}")
    return items


def _source_digest(root: Path) -> str:
    """A digest of the raw text of every ``.py`` file under ``root`` (names and contents)."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


MEMO_NAME = "code_hash.txt"  # in the package's __pycache__: "<source digest> <code hash>"


@cache
def code_hash(root: Path = PACKAGE) -> str:
    """The digest of ``code_items(root)`` (computed once per process).

    Parsing every module is the slow part, so the result is kept in ``__pycache__/MEMO_NAME``
    beside the source digest it was computed from; a process whose sources have the same
    digest reads it back (any edit, even of a comment, parses again, and a comment gives the
    same hash). An unwritable folder only costs the parse.
    """
    source = _source_digest(root)
    memo = root / "__pycache__" / MEMO_NAME
    try:
        saved_source, saved_hash = memo.read_text(encoding="ascii").split()
        if saved_source == source and len(saved_hash) == 64:
            return saved_hash
    except (OSError, ValueError):
        pass
    value = hashlib.sha256("\n".join(code_items(root)).encode()).hexdigest()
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


LOCK_TIMEOUT = 900.0  # [s] the longest wait for another process's compilation of a kernel
_held: dict[str, int] = {}  # lock file -> its descriptor, while this process compiles


def _acquire(path: str) -> bool:
    """Hold the lock file ``path`` (``flock``), waiting up to ``LOCK_TIMEOUT`` for another
    process that holds it; False (nothing held) where locking is not possible or timed out."""
    if fcntl is None or path in _held:
        return False
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError:
        return False
    deadline = time.monotonic() + LOCK_TIMEOUT
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            _held[path] = fd
            return True
        except OSError:
            if time.monotonic() > deadline:
                os.close(fd)
                return False
            time.sleep(0.1)


def _release(path: str) -> None:
    fd = _held.pop(path, None)
    if fd is not None:
        os.close(fd)  # closing the descriptor releases the flock


class CodeKeyedCache(FunctionCache):
    """numba's function cache, its index key extended by ``code_hash()``; a miss (the
    kernel is about to be compiled) says so once per process at a terminal
    (``COMPILING_NOTICE``).

    Processes that miss the same kernel at once (test workers, sweep workers after an
    install) compile it once: a miss takes the kernel's lock file beside its index (waiting
    while another process holds it), looks again, and compiles only if it is still missing,
    holding the lock until the result is saved; the others then load it. The call graph has
    no cycles, so a process waits only for kernels below the ones it holds."""

    def _index_key(self, sig: Any, codegen: Any) -> tuple[Any, ...]:
        return (*super()._index_key(sig, codegen), code_hash())

    def _lock_path(self) -> str:
        return os.path.join(self._cache_path, self._cache_file._index_name + ".lock")

    def load_overload(self, sig: Any, target_context: Any) -> Any:
        loaded = super().load_overload(sig, target_context)
        if loaded is None and _acquire(self._lock_path()):
            loaded = super().load_overload(sig, target_context)  # saved while this waited
            if loaded is not None:
                _release(self._lock_path())
        if loaded is None:
            _tell_compiling()
        return loaded

    def save_overload(self, sig: Any, data: Any) -> None:
        try:
            super().save_overload(sig, data)
        finally:
            _release(self._lock_path())


def njit(*args: Any, **options: Any) -> Any:
    """``numba.njit``; with ``cache=True``, cached under ``code_hash()`` (module docstring)."""
    cached = bool(options.pop("cache", False))

    def decorate(function: Callable[..., Any]) -> Any:
        dispatcher = numba.njit(**options)(function)
        if cached:
            dispatcher._cache = CodeKeyedCache(dispatcher.py_func)
        return dispatcher

    if args and callable(args[0]) and len(args) == 1:
        return decorate(args[0])
    if args:
        raise TypeError("njit: pass options by keyword (njit(cache=True, ...))")
    return decorate


def cached_cfunc(signature: Any, **options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.cfunc(signature)`` compiled through ``CodeKeyedCache`` (loaded from disk when
    a former process compiled the same function, captured values and code)."""

    def decorate(function: Callable[..., Any]) -> Any:
        sig = sigutils.normalize_signature(signature)
        compiled = CFunc(function, sig, locals={}, options=options)
        compiled._cache = CodeKeyedCache(function)  # type: ignore[attr-defined]
        compiled.compile()
        return compiled

    return decorate


__all__ = ["CodeKeyedCache", "cached_cfunc", "code_hash", "code_items", "njit"]
