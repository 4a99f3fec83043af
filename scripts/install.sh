#!/usr/bin/env bash
# Install whitted-mitsuba into ./.venv on a Debian/Ubuntu machine.
#   bash scripts/install.sh          the package and its dependencies
#   bash scripts/install.sh --test   ... plus the test tool (pytest)
# Mitsuba's llvm variants need libLLVM 17 or newer (older ones abort the process): when none is
# installed, libllvm19 is installed with apt (as root, or through sudo).
set -euo pipefail
cd "$(dirname "$0")/.."

extras=""
[ "${1:-}" = "--test" ] && extras="[test]"

if ! ldconfig -p 2>/dev/null | grep -Eq 'libLLVM(-|\.so\.)(1[7-9]|[2-9][0-9])'; then
    echo "install.sh: no libLLVM >= 17 found; installing libllvm19 with apt"
    sudo_cmd=""
    [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq
    $sudo_cmd apt-get install -y -qq libllvm19
fi

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e ".${extras}"
echo "install.sh: installed into .venv ($(.venv/bin/python -c 'import mitsuba; print("mitsuba", mitsuba.__version__)'))"
