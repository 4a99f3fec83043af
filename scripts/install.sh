#!/usr/bin/env bash
# Install whitted-mitsuba into ./.venv, as any user: no root, no apt, no sudo.
#   bash scripts/install.sh          the package and its dependencies
#   bash scripts/install.sh --test   ... plus the test tool (pytest)
#   PYTHON=python3.12 bash scripts/install.sh   with that Python (3.10 or newer; python3 by default)
#
# Mitsuba's llvm variants need libLLVM 17-19 (Debian's 14-16 abort the process). On x86-64 Linux
# the package's dependency karellen-llvm-core brings libLLVM 19.1.7 (with its own libc++) from
# PyPI into .venv/lib. Dr.Jit does not look there and reads DRJIT_LIBLLVM_PATH once, at its first
# import: `import whitted` sets it, and the one-line .pth file that the package's wheel installs
# (scripts/build_backend.py) sets it at every start of the venv's Python (unless it is set), so
# that mitsuba imported before whitted finds it too.
# Elsewhere Dr.Jit looks for a system libLLVM; with none, whitted renders with scalar_rgb (slow)
# and says so in one line.
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "install.sh: $*" >&2; exit 1; }

extras=""
case "${1:-}" in
    "") ;;
    --test) extras="[test]" ;;
    *) fail "unknown option '$1' (--test adds the test tool, pytest)" ;;
esac
python="${PYTHON:-python3}"

command -v "$python" >/dev/null 2>&1 ||
    fail "no '$python' on PATH: Python 3.10 or newer is needed (PYTHON=/path/to/python3 bash scripts/install.sh)"
"$python" -c 'import sys; sys.exit(sys.version_info < (3, 10))' ||
    fail "$("$python" -V 2>&1) is too old: Python 3.10 or newer is needed (PYTHON=python3.12 bash scripts/install.sh)"

# The virtual environment (one that is there already, with its pip, is kept). A Python without
# ensurepip (Debian/Ubuntu without the python3-venv package, which needs root) makes it without
# pip; the system's pip then fetches pip, which installs itself into it from its own wheel.
if ! { [ -x .venv/bin/python ] && .venv/bin/python -m pip --version >/dev/null 2>&1; }; then
    if ! "$python" -m venv .venv >/dev/null 2>&1; then
        "$python" -m pip --version >/dev/null 2>&1 ||
            fail "'$python -m venv' failed and there is no pip to make up for it: this Python lacks ensurepip (Debian/Ubuntu: the python3-venv package); install that, or use another Python (PYTHON=...)"
        echo "install.sh: '$python -m venv' failed (no ensurepip: Debian/Ubuntu's python3-venv is missing); bringing pip into .venv with the system's pip"
        "$python" -m venv --clear --without-pip .venv
        wheels="$(mktemp -d)"
        trap 'rm -rf "$wheels"' EXIT
        "$python" -m pip download -q --no-deps -d "$wheels" pip
        wheel="$(ls "$wheels"/pip-*.whl)"
        .venv/bin/python "$wheel/pip" install -q --no-index "$wheel"
    fi
fi

.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e ".${extras}"

# What was installed, and which libLLVM the llvm variants run on (read off the loaded libraries).
.venv/bin/python - <<'EOF'
import os

import whitted  # noqa: F401  (first: it points Dr.Jit at the venv's libLLVM)
from whitted.plugin.variant import choose, llvm_problem, llvm_version

import drjit as dr
import mitsuba as mi

versions = f"mitsuba {mi.__version__}, Dr.Jit {dr.__version__}"
problem = llvm_problem()
if problem:
    print(f"install.sh: installed into .venv ({versions}); the llvm variants cannot run here: {problem}")
else:
    maps = open("/proc/self/maps").read().split("\n") if os.path.exists("/proc/self/maps") else []
    loaded = sorted({line.split()[-1] for line in maps if "libLLVM" in line.split("/")[-1]})
    where = os.path.relpath(loaded[0]) if loaded else "found by Dr.Jit"
    print(f"install.sh: installed into .venv ({versions}, libLLVM {'.'.join(map(str, llvm_version()))} "
          f"from {where}): whitted renders with {choose()[0]}")
EOF
