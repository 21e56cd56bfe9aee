"""The table law's 4 x 4 x 4 contraction in four-wide vector arithmetic (one lane per output).

A lookup of the table law (``table_law``) is the tensor-product sum of 64 table nodes, each
holding four outputs (Tx/(mu N), Ty/(mu N), Mz/(mu N c), adhesion) as four consecutive
float64, with the cubic Lagrange weights b_j (xi'), c_k (eta'), d_l (phi'):

    r_jk = ((d_0 V_jk0 + d_1 V_jk1) + d_2 V_jk2) + d_3 V_jk3     (16 rows)
    s_j  = ((c_0 r_j0 + c_1 r_j1) + c_2 r_j2) + c_3 r_j3         (4 planes)
    out  = ((b_0 s_0 + b_1 s_1) + b_2 s_2) + b_3 s_3

each V a node's four outputs, each line a four-wide product and sum. The four outputs are
independent, so the four lanes of one vector instruction compute them with exactly the
operations (and roundings) a scalar loop would do in that order: no reassociation, no fused
multiply-add, so the result is the same bit for bit as ``contract_4x4x4_ref``, its plain
twin. numba leaves such straight-line code scalar (its superword vectoriser is off by default
and its loop vectoriser reorders sums only under fastmath), hence the explicit vector IR of
``contract_4x4x4`` (a numba intrinsic: inlined into its caller, no call).

The contraction axis by axis (64 -> 16 -> 4 -> 1 nodes) also needs 84 multiplications a lane
where the weight products b_j c_k d_l of the node-by-node sum need 64 more.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, cast

import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

__all__ = ["contract_4x4x4", "contract_4x4x4_ref"]

_F64 = ir.DoubleType()
_V4 = ir.VectorType(_F64, 4)
_I32 = ir.IntType(32)
_ZERO4 = ir.Constant(ir.VectorType(_I32, 4), [0, 0, 0, 0])
_W4 = types.UniTuple(types.float64, 4)


def _splat(builder: ir.IRBuilder, x: ir.Value) -> ir.Value:
    """<x, x, x, x>."""
    v = builder.insert_element(ir.Constant(_V4, ir.Undefined), x, ir.Constant(_I32, 0))
    return builder.shuffle_vector(v, ir.Constant(_V4, ir.Undefined), _ZERO4)


def _weighted_sum(builder: ir.IRBuilder, w: list[ir.Value], v: list[ir.Value]) -> ir.Value:
    """((w0 v0 + w1 v1) + w2 v2) + w3 v3, lane by lane (w splatted)."""
    acc = builder.fmul(w[0], v[0])
    for m in range(1, 4):
        acc = builder.fadd(acc, builder.fmul(w[m], v[m]))
    return acc


@intrinsic
def _contract(typingctx: Any, arr: Any, base: Any, sj: Any, sk: Any, b: Any, c: Any, d: Any) -> Any:
    """``contract_4x4x4``: (out_0, out_1, out_2, out_3), the module docstring's contraction
    of the float64 array ``arr`` (C-contiguous memory, any number of dimensions, read as flat
    from its first element): node (j, k, l)'s four outputs at the flat offsets
    base + j sj + k sk + 4 l (+0..3), the weight 4-tuples b, c, d. No bounds check: the
    caller's offsets must lie in the array."""
    if not (isinstance(arr, types.Array) and arr.dtype == types.float64):
        return None
    if arr.layout not in ("C", "A"):
        return None
    sig = types.UniTuple(types.float64, 4)(arr, types.intp, types.intp, types.intp, _W4, _W4, _W4)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        ary = context.make_array(signature.args[0])(context, builder, args[0])
        data = ary.data
        base_v, sj_v, sk_v = args[1], args[2], args[3]
        wb, wc, wd = ([_splat(builder, builder.extract_value(t, m)) for m in range(4)]
                      for t in args[4:7])  # fmt: skip
        planes = []
        for j in range(4):
            row_j = builder.add(base_v, builder.mul(sj_v, ir.Constant(sj_v.type, j)))
            rows = []
            for k in range(4):
                row = builder.add(row_j, builder.mul(sk_v, ir.Constant(sk_v.type, k)))
                nodes = []
                for m in range(4):
                    off = builder.add(row, ir.Constant(row.type, 4 * m))
                    p = builder.gep(data, [off], inbounds=True)
                    nodes.append(builder.load(builder.bitcast(p, _V4.as_pointer()), align=8))
                rows.append(_weighted_sum(builder, wd, nodes))
            planes.append(_weighted_sum(builder, wc, rows))
        out = _weighted_sum(builder, wb, planes)
        lanes = [builder.extract_element(out, ir.Constant(_I32, m)) for m in range(4)]
        return context.make_tuple(builder, signature.return_type, lanes)

    return sig, codegen


_Weights = tuple[float, float, float, float]
# the intrinsic as its compiled callers see it (numba passes the typing context itself)
contract_4x4x4 = cast(
    "Callable[[np.ndarray, int, int, int, _Weights, _Weights, _Weights], _Weights]", _contract
)


def contract_4x4x4_ref(
    flat: np.ndarray,
    base: int,
    sj: int,
    sk: int,
    b: tuple[float, float, float, float],
    c: tuple[float, float, float, float],
    d: tuple[float, float, float, float],
) -> tuple[float, float, float, float]:
    """Readable twin of ``contract_4x4x4`` on a flat float64 array: the module docstring's
    sums in the same order, one output at a time (Python floats: the same roundings)."""
    out = []
    for q in range(4):

        def node(j: int, k: int, m: int, q: int = q) -> float:
            return float(flat[base + j * sj + k * sk + 4 * m + q])

        def wsum(w: tuple[float, ...], f: Any) -> float:
            return ((w[0] * f(0) + w[1] * f(1)) + w[2] * f(2)) + w[3] * f(3)

        out.append(wsum(b, lambda j: wsum(c, lambda k: wsum(d, lambda m: node(j, k, m)))))
    return out[0], out[1], out[2], out[3]
