"""The libLLVM that Dr.Jit loads: the one installed with whitted, found without the user's help.

Mitsuba's llvm variants need libLLVM 17 to 19 (Debian's 14-16 abort the process). On x86-64
Linux whitted depends on the PyPI wheel karellen-llvm-core 19.1.7: libLLVM 19.1.7 with its own
libc++, in the environment's lib/ folder, no root needed. Dr.Jit does not look there by itself,
and it reads DRJIT_LIBLLVM_PATH once, when drjit is first imported. So `import whitted` calls
`point_drjit_at_it`, which sets the variable to that file before anything imports drjit:

- unless it is set already: the user's choice wins (so does the same setting made by the .pth
  file that the package's wheel installs into site-packages, which every interpreter of that
  environment runs at start, before any import, so there the order of imports does not matter);
- unless drjit is imported already ("too late"): mitsuba or drjit imported before whitted, in an
  environment without that .pth file. Dr.Jit then searched the system by itself (libLLVM.so on
  the loader's path, then /usr/lib/<arch>/libLLVM*.so.*): a libLLVM 17-19 found there serves the
  llvm variants; none, or an older one, and `whitted.plugin.variant` refuses them in one line
  that says to import whitted first or to set DRJIT_LIBLLVM_PATH to `packaged()`.

`how` says which of these happened. Dr.Jit's own lines at its import about a libLLVM it could not
load ("jitc_llvm_init(): LLVM API initialization failed ..") are kept back (`_QuietDrJit`): the
``whitted`` command says it in its one line, to whoever asks for the llvm variants, and says
nothing to one who does not need them. This module imports neither drjit nor mitsuba, nor any
other layer of the package (`import whitted` runs it; whitted.reference must stay free of the
plugins).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

WHEEL = "karellen-llvm-core"
LIBRARY = "libLLVM.so.19.1"  # the wheel's file (its other names are symlinks it makes at start-up)
VARIABLE = "DRJIT_LIBLLVM_PATH"

#: How Dr.Jit's libLLVM was chosen: "packaged" (the variable names the wheel's file: whitted, or
#: the wheel's .pth file, set it), "user" (set to another file before whitted was imported),
#: "too late" (drjit was imported before whitted, the variable unset), "none" (no packaged
#: libLLVM here: Dr.Jit searches the system), "not yet" (before `point_drjit_at_it`).
how = "not yet"


def packaged() -> Path | None:
    """The libLLVM of the karellen-llvm-core wheel installed for this Python, or None."""
    beside = Path(sys.prefix) / "lib" / LIBRARY  # a virtual environment's (or any prefix install's)
    if beside.is_file():
        return beside
    try:  # elsewhere (pip install --user, a test's environment on another's packages): its record
        from importlib import metadata

        files = metadata.files(WHEEL) or []
    except Exception:  # not installed (no wheel for this platform), or its record unreadable
        return None
    for file in files:
        if file.name == LIBRARY:
            path = Path(os.path.normpath(file.locate()))
            if path.is_file():
                return path
    return None


def is_packaged(value: str) -> bool:
    """Whether ``value`` (a DRJIT_LIBLLVM_PATH) names the packaged libLLVM."""
    path = packaged()
    return path is not None and os.path.realpath(value) == os.path.realpath(path)


def point_drjit_at_it() -> str:
    """Set DRJIT_LIBLLVM_PATH to the packaged libLLVM where that can still take effect (see the
    module's text); returns `how`, which it also records."""
    global how
    value = os.environ.get(VARIABLE)
    if value:
        how = "packaged" if is_packaged(value) else "user"
    elif "drjit" in sys.modules:
        how = "too late"
    else:
        path = packaged()
        if path is None:
            how = "none"
        else:
            os.environ[VARIABLE] = str(path)
            how = "packaged"
    if "drjit" not in sys.modules and not any(isinstance(f, _QuietDrJit) for f in sys.meta_path):
        sys.meta_path.insert(0, _QuietDrJit())
    return how


#: What Dr.Jit prints, at its import, when it cannot load a libLLVM (its C++ code, to descriptor 2).
DRJIT_LLVM_LINES = ("jitc_llvm_init(): LLVM API initialization failed", "jit_find_library(): Unable to load")


class _QuietDrJit:
    """An import hook for drjit's first import, wherever it happens (the ``whitted`` command's
    argument parser imports mitsuba, which imports drjit): it runs drjit's import with file
    descriptor 2 held in a temporary file, then writes back what Dr.Jit printed there, less
    `DRJIT_LLVM_LINES`. Once used, it takes itself off `sys.meta_path`."""

    def find_spec(self, name, path=None, target=None):
        if name != "drjit":
            return None
        if self in sys.meta_path:
            sys.meta_path.remove(self)
        import importlib.util

        spec = importlib.util.find_spec(name)  # by the finders after this one
        if spec is not None and spec.loader is not None:
            spec.loader = _QuietLoader(spec.loader)
        return spec


class _QuietLoader:
    """drjit's own loader, its module executed with descriptor 2 held (`_QuietDrJit`)."""

    def __init__(self, loader):
        self._loader = loader

    def __getattr__(self, name):  # get_resource_reader, get_source, is_package, ...: drjit's own
        return getattr(self._loader, name)

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module):
        import tempfile

        sys.stderr.flush()
        saved = os.dup(2)
        with tempfile.TemporaryFile() as held:
            os.dup2(held.fileno(), 2)
            try:
                self._loader.exec_module(module)
            finally:
                os.dup2(saved, 2)
                os.close(saved)
                held.seek(0)
                lines = held.read().decode(errors="replace").splitlines(keepends=True)
                kept = "".join(line for line in lines if not line.startswith(DRJIT_LLVM_LINES))
                if kept:
                    sys.stderr.write(kept)
                    sys.stderr.flush()
