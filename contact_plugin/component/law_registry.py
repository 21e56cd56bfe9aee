"""The user-law addresses registered in this process: the only ones the native kernel calls.

A model stores a user law as a raw function address (``ContactParam.USER_LAW``). A model file
can carry any number there, and a model saved in another process carries an address that is
meaningless here; calling either would jump anywhere. ``user_law`` registers the address of
each cfunc it checks (and keeps alive); the kernel refuses a block whose user-law address is
not in this process's table (``contact_plugin.component.validate``).

The table is a ctypes array of this process; compiled code reaches it through the external
symbol ``SYMBOL`` (``llvmlite.binding.add_symbol``, resolved when machine code is linked or
loaded from numba's cache), so the cached kernels need no per-process constant.
"""

from __future__ import annotations

import ctypes
from typing import Any

import llvmlite.binding as llvm
import numpy as np
from llvmlite import ir
from numba import carray, types
from numba.core import cgutils
from numba.extending import intrinsic

from contact_plugin.errors import ContactInputError
from contact_plugin.kernel_cache import njit

SYMBOL = "contact_plugin_user_law_registry"
CAPACITY = 1024  # user laws per process

_TABLE = (ctypes.c_int64 * (CAPACITY + 1))()  # [count, address, address, ...]
_CELL = ctypes.c_int64(ctypes.addressof(_TABLE))  # the table's address, behind SYMBOL
llvm.add_symbol(SYMBOL, ctypes.addressof(_CELL))


def register(address: int) -> None:
    """Allow the kernel to call the cfunc at ``address`` (idempotent)."""
    if is_registered(address):
        return
    count = int(_TABLE[0])
    if count >= CAPACITY:
        raise ContactInputError(
            f"creep_law: {CAPACITY} user laws are registered in this process already "
            "(reuse one cfunc for several models)"
        )
    _TABLE[1 + count] = int(address)
    _TABLE[0] = count + 1


def is_registered(address: float | int) -> bool:
    """True if ``address`` was registered in this process."""
    count = int(_TABLE[0])
    return any(_TABLE[1 + i] == address for i in range(count))


def _table_address_typer(typingctx):
    def codegen(context, builder, signature, args):
        cell = cgutils.add_global_variable(builder.module, ir.IntType(64), SYMBOL)
        cell.linkage = "external"
        return builder.load(cell)

    return types.intp(), codegen


_table_address: Any = intrinsic(_table_address_typer)


def _voidptr_typer(typingctx, address):
    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return types.voidptr(address), codegen


_voidptr: Any = intrinsic(_voidptr_typer)


@njit(cache=True, _nrt=True)  # numba.carray needs NRT; block_problem_nb has none
def registered_nb(address):
    """``is_registered`` in compiled code (``address`` a float64 or integer)."""
    table = carray(_voidptr(_table_address()), (CAPACITY + 1,), np.int64)
    for i in range(table[0]):  # noqa: SIM110 (a loop in compiled code)
        if float(table[1 + i]) == address:
            return True
    return False


__all__ = ["CAPACITY", "SYMBOL", "is_registered", "register", "registered_nb"]
