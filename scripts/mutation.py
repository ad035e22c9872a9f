"""Mutation testing of a few modules against a few test files: mutmut in a scratch copy of the checkout.

    .venv/bin/python scripts/mutation.py sandbox/sim/worlds.py --tests tests/test_worlds.py tests/test_mutants_sim.py

`[tool.mutmut]` in pyproject.toml mutates every module of sandbox/sim, sandbox/studies and
sandbox/checkpoint.py against the whole fast tier (`.venv/bin/mutmut run --max-children 1`), which
takes hours on two cores. This runs the same tool on the modules given, with only the tests given
(always with --fast), on one process, in a copy of the checkout (its files as they are now, edits
included), so the checkout's own mutants/ and settings are left alone. It prints each status's
count and every mutant that was not killed, with its change; docs/reference/reproducibility.md says how each
survivor was judged.
"""

from __future__ import annotations

import argparse
import collections
import json
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
MUTMUT = pathlib.Path(sys.executable).with_name("mutmut")


def copy_checkout(target: pathlib.Path) -> None:
    """The checkout's tracked and untracked (not ignored) files, as they are in the work tree."""
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                            check=True, capture_output=True).stdout.decode().split("\0")
    for name in filter(None, listed):
        source = ROOT / name
        if source.is_file():
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / name)


def narrow(pyproject: pathlib.Path, modules: list[str], tests: list[str]) -> None:
    text = pyproject.read_text()
    text, mutated = re.subn(r"(?m)^only_mutate = \[.*\]$", "only_mutate = " + json.dumps(modules), text)
    text, selected = re.subn(r"(?m)^pytest_add_cli_args_test_selection = \[.*\]$",
                             "pytest_add_cli_args_test_selection = " + json.dumps(tests), text)
    if not (mutated and selected):
        sys.exit("scripts/mutation.py: pyproject.toml's [tool.mutmut] lacks only_mutate or its test selection")
    pyproject.write_text(text)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("modules", nargs="+", help="files to mutate, e.g. sandbox/sim/worlds.py")
    parser.add_argument("--tests", nargs="+", required=True, help="test files that are run (with --fast)")
    parser.add_argument("--keep", metavar="DIR", help="run in DIR (kept, with mutants/ for `mutmut show`)")
    args = parser.parse_args(argv)
    work = pathlib.Path(args.keep or tempfile.mkdtemp(prefix="sandbox-mutation-"))
    work.mkdir(parents=True, exist_ok=True)
    copy_checkout(work)
    narrow(work / "pyproject.toml", args.modules, args.tests)
    print(f"scripts/mutation.py: mutmut in {work} on {', '.join(args.modules)}", flush=True)
    run = subprocess.run([str(MUTMUT), "run", "--max-children", "1"], cwd=work, capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stdout[-3000:], run.stderr[-3000:], sep="\n")
        return run.returncode
    results = subprocess.run([str(MUTMUT), "results", "--all", "true"], cwd=work, capture_output=True, text=True,
                             check=True).stdout
    status = dict(line.strip().rsplit(": ", 1) for line in results.splitlines() if ": " in line)
    counts = collections.Counter(status.values())
    print(", ".join(f"{name} {n}" for name, n in sorted(counts.items())), f"of {len(status)} mutants")
    for name, state in status.items():
        if state != "killed":
            shown = subprocess.run([str(MUTMUT), "show", name], cwd=work, capture_output=True, text=True).stdout
            change = [line for line in shown.splitlines() if re.match(r"^[-+][^-+]", line)]
            print(f"\n{name}: {state}", *change, sep="\n")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
