"""The package's build backend: setuptools', and one file more in every wheel it builds.

That file is ``whitted-libllvm.pth``, at the top of site-packages. Python runs its one line at
every start of an interpreter of that environment, before any import: it points Dr.Jit at the
libLLVM that the karellen-llvm-core wheel put in the environment's lib/ (unless
DRJIT_LIBLLVM_PATH is set already), so that a script that imports mitsuba before whitted gets it
too (`whitted.libllvm` says why Dr.Jit needs to be told). It imports nothing of the package, and
does nothing where that file is not there. setuptools can put no file outside a package, so the
wheel is written again with it, its RECORD entry included; editable wheels (``pip install -e``)
get it too, without setuptools' caution about editable installs.
"""

from __future__ import annotations

import base64
import hashlib
import os
import warnings
import zipfile
from pathlib import Path

from setuptools import build_meta
from setuptools.build_meta import *  # noqa: F403  (every hook not named here is setuptools')

PTH_NAME = "whitted-libllvm.pth"
PTH_LINE = (
    'import os, sys; p = os.path.join(sys.prefix, "lib", "libLLVM.so.19.1"); '
    'os.path.isfile(p) and os.environ.setdefault("DRJIT_LIBLLVM_PATH", p)\n'
)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    name = build_meta.build_wheel(wheel_directory, config_settings, metadata_directory)
    add_pth(Path(wheel_directory) / name)
    return name


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    with warnings.catch_warnings():
        # setuptools' 10-line caution on every editable install, about folders named like the
        # package in the working directory: the package's folder is plugins/whitted, none is
        warnings.filterwarnings("ignore", message="Editable installation")
        name = build_meta.build_editable(wheel_directory, config_settings, metadata_directory)
    add_pth(Path(wheel_directory) / name)
    return name


def add_pth(wheel: Path) -> None:
    """Write ``wheel`` again with the .pth file at its top and a line for it in its RECORD."""
    data = PTH_LINE.encode()
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    rewritten = wheel.with_name(wheel.name + ".tmp")
    with zipfile.ZipFile(wheel) as old, zipfile.ZipFile(rewritten, "w", zipfile.ZIP_DEFLATED) as new:
        for item in old.infolist():
            content = old.read(item.filename)
            if item.filename.endswith(".dist-info/RECORD"):
                content += f"{PTH_NAME},sha256={digest},{len(data)}\n".encode()
            new.writestr(item, content)
        new.writestr(PTH_NAME, data)
    os.replace(rewritten, wheel)
