"""Choosing a Mitsuba variant safely.

Mitsuba's ``llvm_ad_rgb`` variant JIT-compiles kernels with a libLLVM (the one installed with
whitted, `whitted.libllvm`, or the system's). With LLVM 16 or older the process *aborts* at the first kernel ("LLVM ERROR: Cannot select ... fminimum"), which no
``try`` can catch. So the LLVM version is checked before any kernel runs:

- a variant asked for by name that cannot run raises `WhittedError` with the fix;
- with no variant asked for, `choose()` takes cuda_ad_rgb where a GPU is present, else llvm_ad_rgb
  when LLVM is new enough, else scalar_rgb with a warning that it is slow and how to fix it.

Every variant Mitsuba ships renders: rgb, spectral (the film develops RGB from the wavelengths
each camera ray samples) and mono. Polarised ones are refused in one line (Whitted's model, and
our BSDFs, carry unpolarised light), with the unpolarised variant to use instead.

A message's way out is written for whoever asked (`speaking_to`): ``--variant X`` and
``--integrator X`` when the ``whitted`` command runs, ``whitted.register('X')`` and
``mi.render(scene, integrator=mi.load_dict({'type': 'X'}))`` for a Python caller.

Which libLLVM Dr.Jit loads is chosen before drjit is first imported (`whitted.libllvm`: the one
installed with whitted, unless the user set DRJIT_LIBLLVM_PATH or imported drjit first); the
messages here say what went wrong in those terms: a DRJIT_LIBLLVM_PATH naming a missing file,
mitsuba imported before whitted, or no wheel for this platform and no system LLVM (Dr.Jit's own
line about it, at its import, is kept back: these say it, once, to whoever needs the llvm variants).

The environment variable WHITTED_FAKE_LLVM_VERSION (e.g. "15.0.6") pretends that LLVM version is
loaded: it exists so that the guard itself can be tested on a machine with a good LLVM.
"""

from __future__ import annotations

import os

from .. import libllvm
from ..errors import WhittedError

MIN_LLVM_MAJOR = 17
DEFAULT_VARIANTS = ("cuda_ad_rgb", "llvm_ad_rgb", "scalar_rgb")
_AUDIENCE = ["python"]  # who reads the messages: "python", or "cli" while the command runs


class speaking_to:
    """``with speaking_to("cli"):`` the messages' ways out are command-line options (the
    ``whitted`` command's main runs its command so); outside, Python code."""

    def __init__(self, audience: str):
        self.audience = audience

    def __enter__(self):
        _AUDIENCE.append(self.audience)
        return self

    def __exit__(self, *exc_info):
        _AUDIENCE.pop()
        return False


def speaking_to_cli() -> bool:
    """Whether the ``whitted`` command is the one asking (see `speaking_to`)."""
    return _AUDIENCE[-1] == "cli"


def use_variant(variant: str) -> str:
    """How the caller asks for ``variant``."""
    return f"--variant {variant}" if speaking_to_cli() else f"whitted.register('{variant}')"


def use_integrator(name: str) -> str:
    """How the caller renders a scene with Mitsuba's integrator ``name`` instead."""
    if speaking_to_cli():
        return f"--integrator {name}"
    return f"mi.render(scene, integrator=mi.load_dict({{'type': '{name}'}}))"


def llvm_fix() -> str:
    """The ways out when the llvm variants cannot run, for this machine and this process
    (`whitted.libllvm.how`)."""
    path = libllvm.packaged()
    scalar = f"or use {use_variant('scalar_rgb')} (slow)"
    system = "install libLLVM 17-19 (Debian/Ubuntu: apt-get install libllvm19) and set DRJIT_LIBLLVM_PATH to it"
    if path is not None and libllvm.how == "too late":
        return (
            f"mitsuba (or drjit) was imported before whitted, too late for whitted to point Dr.Jit at "
            f"the libLLVM 19 installed with it: import whitted first, or set DRJIT_LIBLLVM_PATH={path} "
            f"before Python starts; {scalar}"
        )
    if path is not None and libllvm.how == "user":
        return (
            f"unset DRJIT_LIBLLVM_PATH (whitted then uses the libLLVM 19 installed with it, {path}) "
            f"or set it to a libLLVM 17-19; {scalar}"
        )
    if path is not None:  # the packaged one, and it did not serve
        return (
            f"the libLLVM installed with whitted ({path}) did not serve: reinstall it (pip install "
            f"--force-reinstall {libllvm.WHEEL}==19.1.7), or {system}; {scalar}"
        )
    return (
        f"on x86-64 Linux, pip install {libllvm.WHEEL}==19.1.7 (libLLVM 19, no root needed; "
        f"scripts/install.sh does); elsewhere {system} where Dr.Jit does not find it; {scalar}"
    )


def not_loaded() -> str:
    """Why no libLLVM could be loaded, as far as this process can tell."""
    value = os.environ.get(libllvm.VARIABLE)
    if value and libllvm.how == "user":
        if not os.path.exists(value):
            return f"DRJIT_LIBLLVM_PATH names {value}, which does not exist"
        return f"Dr.Jit could not load DRJIT_LIBLLVM_PATH's {value}"
    return "no libLLVM could be loaded"


def unpolarised(variant: str) -> str:
    """The variant without polarisation: llvm_ad_spectral_polarized -> llvm_ad_spectral."""
    return variant.replace("_polarized", "")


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
        return f"{not_loaded()}; {llvm_fix()}"
    if version[0] < MIN_LLVM_MAJOR:
        found = ".".join(str(v) for v in version)
        return (
            f"LLVM {found} is too old for Mitsuba's llvm variants (they need LLVM {MIN_LLVM_MAJOR} "
            f"or newer and would abort); {llvm_fix()}"
        )
    return None


def cuda_problem(variant: str = "cuda_ad_rgb") -> str | None:
    """Why the cuda variants (``variant``) cannot run here, or None when they can."""
    import drjit as dr

    if not dr.has_backend(dr.JitBackend.CUDA):
        llvm, scalar = variant.replace("cuda_ad_", "llvm_ad_"), variant.replace("cuda_ad_", "scalar_")
        return f"no CUDA GPU or driver was found; use {use_variant(llvm)} or {use_variant(scalar)}"
    return None


def check(variant: str) -> None:
    """Raise WhittedError when ``variant`` cannot run on this machine."""
    import mitsuba as mi

    if variant not in mi.variants():
        raise WhittedError(f"unknown Mitsuba variant '{variant}' (available: {', '.join(mi.variants())})")
    if "polarized" in variant:
        raise WhittedError(
            f"variant '{variant}' is polarised: whitted's plugins carry unpolarised "
            f"light; use {use_variant(unpolarised(variant))}"
        )
    problem = (
        llvm_problem()
        if variant.startswith("llvm_")
        else (cuda_problem(variant) if variant.startswith("cuda_") else None)
    )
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
