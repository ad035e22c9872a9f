#!/usr/bin/env bash
# Set up a fresh machine: system packages (Chromium for the viewer's browser tests), a virtual
# environment in .venv, and the pinned Python packages of constraints.txt.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" = "0" ]; then
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
    else
        echo "setup.sh: chromium is missing and this is not root; the browser tests will fail" >&2
    fi
fi
PYTHON="${PYTHON:-python3}"
[ -d .venv ] || "$PYTHON" -m venv .venv
.venv/bin/pip install -q --upgrade pip
# torch==2.13.0 is the CPU build; constraints.txt pins every package so runs are reproducible.
.venv/bin/pip install -q -c constraints.txt -e '.[dev]'
.venv/bin/python -m ipykernel install --user --name sandbox >/dev/null
echo "setup.sh: ready; activate with 'source .venv/bin/activate'"
