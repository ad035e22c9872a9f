"""Write the world-option table of docs/reference/commands.md from the SimConfig declarations.

    .venv/bin/python scripts/world_options_table.py            # rewrite the table in place
    .venv/bin/python scripts/world_options_table.py --check    # exit 1 if the table is out of date

The table sits between two markers (`sandbox.sim.world_options.TABLE_START`, `TABLE_END`); the
text around it is left as it is. tests/test_world_options.py fails while the two differ.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

from sandbox.files import write_text
from sandbox.sim import world_options
from sandbox.sim.config import SimConfig

DOC = pathlib.Path(__file__).resolve().parents[1] / "docs" / "reference" / "commands.md"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only say whether the table is up to date (exit 1 if not)")
    args = parser.parse_args(argv)
    text = DOC.read_text(encoding="utf-8")
    updated = world_options.with_table(text, SimConfig)
    if args.check:
        print(f"{DOC.name}: the world-option table is {'up to date' if updated == text else 'out of date'}")
        return int(updated != text)
    if updated != text:
        write_text(DOC, updated)
    print(f"{DOC.name}: the world-option table {'rewritten' if updated != text else 'was up to date'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
