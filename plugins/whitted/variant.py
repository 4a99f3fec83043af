"""Choosing a Mitsuba variant safely.

Mitsuba's ``llvm_ad_rgb`` variant JIT-compiles kernels with the system's libLLVM. With LLVM 16 or
older the process *aborts* at the first kernel ("LLVM ERROR: Cannot select ... fminimum"), which no
``try`` can catch. So the LLVM version is checked before any kernel runs:

- a variant asked for by name that cannot run raises `WhittedError` with the fix;
- with no variant asked for, `choose()` takes cuda_ad_rgb where a GPU is present, else llvm_ad_rgb
  when LLVM is new enough, else scalar_rgb with a warning that it is slow and how to fix it.

The environment variable WHITTED_FAKE_LLVM_VERSION (e.g. "15.0.6") pretends that LLVM version is
loaded: it exists so that the guard itself can be tested on a machine with a good LLVM.
"""

from __future__ import annotations

import os

from .errors import WhittedError

MIN_LLVM_MAJOR = 17
DEFAULT_VARIANTS = ("cuda_ad_rgb", "llvm_ad_rgb", "scalar_rgb")
LLVM_FIX = ("install a newer LLVM (on Debian/Ubuntu: apt-get install -y libllvm19; "
            "Dr.Jit finds it by itself, or set DRJIT_LIBLLVM_PATH), or use --variant scalar_rgb (slow)")


def llvm_version() -> tuple[int, int, int]:
    """The version of the libLLVM that Dr.Jit loads, (-1, -1, -1) when none could be loaded."""
    fake = os.environ.get("WHITTED_FAKE_LLVM_VERSION")
    if fake:
        parts = [int(p) for p in fake.split(".")] + [0, 0]
        return tuple(parts[:3])
    import drjit as dr

    return tuple(dr.detail.llvm_version())


def llvm_problem() -> str | None:
    """Why the llvm variants cannot run here, or None when they can."""
    version = llvm_version()
    if version[0] < 0:
        return f"no libLLVM could be loaded; {LLVM_FIX}"
    if version[0] < MIN_LLVM_MAJOR:
        found = ".".join(str(v) for v in version)
        return (f"LLVM {found} is too old for Mitsuba's llvm variants (they need LLVM {MIN_LLVM_MAJOR} "
                f"or newer and would abort); {LLVM_FIX}")
    return None


def cuda_problem() -> str | None:
    """Why the cuda variants cannot run here, or None when they can."""
    import drjit as dr

    if not dr.has_backend(dr.JitBackend.CUDA):
        return "no CUDA GPU or driver was found; use --variant llvm_ad_rgb or scalar_rgb"
    return None


def check(variant: str) -> None:
    """Raise WhittedError when ``variant`` cannot run on this machine."""
    import mitsuba as mi

    if variant not in mi.variants():
        raise WhittedError(f"unknown Mitsuba variant '{variant}' (available: {', '.join(mi.variants())})")
    if not variant.endswith("_rgb"):
        raise WhittedError(f"variant '{variant}' is not supported: whitted renders RGB only "
                           f"(use cuda_ad_rgb, llvm_ad_rgb or scalar_rgb)")
    problem = llvm_problem() if variant.startswith("llvm_") else (
        cuda_problem() if variant.startswith("cuda_") else None)
    if problem:
        raise WhittedError(f"variant '{variant}' cannot run: {problem}")


def choose(requested: str | None = None) -> tuple[str, str | None]:
    """The variant to use and a warning line (or None), without activating it.

    ``requested``: a variant name, or None for the best one that runs here.
    """
    if requested:
        check(requested)
        return requested, None
    if cuda_problem() is None:
        return "cuda_ad_rgb", None
    problem = llvm_problem()
    if problem is None:
        return "llvm_ad_rgb", None
    return "scalar_rgb", f"falling back to scalar_rgb, which is slow: {problem}"


def activate(requested: str | None = None) -> tuple[str, str | None]:
    """Choose a variant (unless one is active and none was requested) and make it Mitsuba's."""
    import mitsuba as mi

    current = mi.variant()
    if requested is None and current is not None:
        check(current)  # set by the caller: still refuse one that would abort
        return current, None
    variant, warning = choose(requested)
    if current != variant:
        mi.set_variant(variant)
    return variant, warning
