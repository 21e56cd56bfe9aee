"""Shaped views of part of a flat float64 array inside compiled code, without numba's reshape.

numba's ``ndarray.reshape`` goes through a C helper (``numba_attempt_nocopy_reshape``) on
every call; in the native callback, run once per ``mj_step``, the few reshapes of the scratch
and of the table law's packed table cost about a tenth of a microsecond per call. A view
built here is a ``numba.carray`` on the same memory, after a bounds check: it never reaches
past the end of the array it is taken from (a shorter array gives ``_fits`` False, and the
callers then do what they do for a missing table).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import carray, types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import populate_array

from contact_plugin.kernel_cache import njit


def _as_voidptr_typer(typingctx, address):
    """An integer address as a ``void*`` (for ``numba.carray``)."""

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return types.voidptr(address), codegen


_as_voidptr: Any = intrinsic(_as_voidptr_typer)


@njit(inline="always")
def _fits(array, start, size):
    """``array[start : start + size]`` lies inside ``array`` (start >= 0, size >= 0)."""
    return start >= 0 and size >= 0 and start + size <= array.shape[0]


def _data_address_typer(typingctx, array):
    """The address of an array's first element, as an integer."""

    def codegen(context, builder, signature, args):
        ary = context.make_array(signature.args[0])(context, builder, args[0])
        return builder.ptrtoint(ary.data, cgutils.intp_t)

    return types.intp(array), codegen


_data_address: Any = intrinsic(_data_address_typer)


def _matrix_at_typer(typingctx, address, rows, cols):
    """A C-contiguous (rows, cols) float64 array on the memory at ``address``, owned by no one
    (``numba.carray`` without its compiled wrapper, so it also builds in a function compiled
    without numba's reference counting: ``native.pairs_passive_nb``)."""
    matrix = types.Array(types.float64, 2, "C")

    def codegen(context, builder, signature, args):
        view = context.make_array(matrix)(context, builder)
        n_rows = context.cast(builder, args[1], signature.args[1], types.intp)
        n_cols = context.cast(builder, args[2], signature.args[2], types.intp)
        item = context.get_constant(types.intp, 8)
        populate_array(
            view,
            data=builder.inttoptr(args[0], view.data.type),
            shape=cgutils.pack_array(builder, [n_rows, n_cols]),
            strides=cgutils.pack_array(builder, [builder.mul(n_cols, item), item]),
            itemsize=item,
            meminfo=None,
        )
        return view._getvalue()

    return matrix(address, rows, cols), codegen


_matrix_at: Any = intrinsic(_matrix_at_typer)


@njit(inline="always")
def _view2(array, start, rows, cols):
    """``array[start : start + rows * cols].reshape((rows, cols))`` as a C-contiguous view;
    the caller has checked ``_fits(array, start, rows * cols)``."""
    return _matrix_at(_data_address(array) + 8 * start, rows, cols)


@njit(inline="always")
def _view5(array, start, n0, n1, n2, n3, n4):
    """The five-dimensional twin of ``_view2`` (the caller has checked the size with
    ``_fits``)."""
    return carray(_as_voidptr(array.ctypes.data + 8 * start), (n0, n1, n2, n3, n4), np.float64)
