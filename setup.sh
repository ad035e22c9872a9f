#!/usr/bin/env bash
# Set up this checkout, idempotently: the system tools the tests need, a virtual environment in
# .venv holding the pinned packages of constraints.txt (this package editable, with its dev
# extras: pytest, Jupyter Lab, nbconvert, MuJoCo), and a Jupyter kernel "sandbox" inside .venv.
# A second run with nothing changed checks each step and skips it, in a few seconds.
#   PYTHON=python3.12 bash setup.sh    # the interpreter for a new .venv (default python3)
set -euo pipefail
cd "$(dirname "$0")"
PATH="$PATH:/usr/sbin:/sbin"  # ip lives in /usr/sbin, outside a normal user's PATH

# System tools, as "command:Debian package": chromium for the viewer's browser tests; unshare and
# ip for the Ray tests, which run in a network namespace that has only a loopback interface.
missing=()
for tool in chromium:chromium unshare:util-linux ip:iproute2; do
    command -v "${tool%%:*}" >/dev/null 2>&1 || missing+=("${tool#*:}")
done
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
        echo "setup.sh: installing ${missing[*]}" >&2
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
    else
        echo "setup.sh: missing ${missing[*]} (needs root and apt-get); the tests that use them will fail" >&2
    fi
fi

# The virtual environment; recreated if its interpreter no longer runs (e.g. the checkout moved).
if ! .venv/bin/python -c "" >/dev/null 2>&1; then
    "${PYTHON:-python3}" -m venv --clear .venv
fi

# Python packages, installed only when the files that decide them changed since the last install
# (the stamp holds their hash), or when .venv's sandbox is not this checkout's.
stamp=.venv/setup-stamp
want="$(cat pyproject.toml constraints.txt setup.sh | sha256sum | cut -d ' ' -f 1)"
root="$(pwd -P)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ] || ! (cd / && "$root/.venv/bin/python" -c \
        "import os, sys, sandbox; sys.exit(os.path.realpath(sandbox.__file__) != '$root/sandbox/__init__.py')" \
        2>/dev/null); then
    rm -f "$stamp"
    # pip's output (and setuptools' editable-install banner) goes to a log, shown only on failure
    log=.venv/pip-install.log
    quietly() { "$@" >"$log" 2>&1 || { cat "$log" >&2; echo "setup.sh: failed: $*" >&2; exit 1; }; }
    echo "setup.sh: upgrading pip in .venv" >&2
    quietly .venv/bin/python -m pip install -q --upgrade pip
    # torch==2.13.0 is the CPU build; constraints.txt pins every package so runs are reproducible.
    echo "setup.sh: installing the pinned Python packages into .venv (torch, warp, Jupyter and the rest;" \
         "about 5 min on a first run, mostly downloads; pip's log: $log)" >&2
    quietly .venv/bin/python -m pip install -q -c constraints.txt -e '.[dev]'
    echo "setup.sh: installed the Python packages" >&2
    echo "$want" > "$stamp"
fi

# The notebooks' kernel, registered in .venv (--sys-prefix), not over the user-wide kernels.
if [ ! -f .venv/share/jupyter/kernels/sandbox/kernel.json ]; then
    echo "setup.sh: registering the Jupyter kernel 'sandbox' in .venv" >&2
    .venv/bin/python -m ipykernel install --sys-prefix --name sandbox --display-name "Python (sandbox)" >/dev/null
fi
echo "setup.sh: ready; run .venv/bin/sandbox, or activate with 'source .venv/bin/activate'"
