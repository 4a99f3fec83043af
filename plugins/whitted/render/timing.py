"""Where a render's time goes: Dr.Jit's record of the kernels it compiled and launched.

`kernel_history` records for a ``with`` block only; `compile_seconds` sums what compiling took
(code generation and the LLVM / CUDA back end), 0 on a kernel-cache hit.
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi


class kernel_history:
    """Dr.Jit's kernel history, recorded for a ``with`` block only: on at its start (after
    dropping what was there), read into ``kernels`` and off again however the block ends, so that
    a failed or interrupted render leaves no recording on for the rest of the process."""

    def __init__(self):
        self.kernels: list = []

    def __enter__(self):
        self.jit = dr.is_jit_v(mi.Float)
        if self.jit:
            dr.set_flag(dr.JitFlag.KernelHistory, True)
            dr.kernel_history()  # drop what came before
        return self

    def __exit__(self, *exc_info):
        if self.jit:
            try:
                self.kernels = dr.kernel_history()
            finally:
                dr.set_flag(dr.JitFlag.KernelHistory, False)
        return False


def compile_seconds(history) -> float:
    seconds = 0.0
    for kernel in history:
        if str(kernel.get("type")).endswith("JIT"):
            seconds += (kernel.get("codegen_time", 0.0) + kernel.get("backend_time", 0.0)) / 1000.0
    return seconds
