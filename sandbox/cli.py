"""The `sandbox` command line: one subcommand per module in `sandbox.commands`.

Each command module defines `add_arguments(parser)` and `run(args) -> int`. Modules are imported
only when their command runs, so `sandbox --help` stays fast and heavy imports (warp, torch,
meshcat) happen at their boundary. Bad input raises `UsageError`, which becomes one line on stderr
and exit status 2, never a traceback; so does a disk that cannot take a write (`files.NO_ROOM`).
Ctrl-C is `sandbox: interrupted` and exit status 130, for every command.
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import sys

from sandbox.errors import NO_ROOM, UsageError

COMMANDS = {
    "rollout": ("sandbox.commands.rollout", "simulate one creature with a built-in gait or a genome"),
    "bench": ("sandbox.commands.bench", "measure simulator throughput"),
    "benchmark": ("sandbox.commands.benchmark", "benchmarks of evolution (PDE against random search) and of sweeps"),
    "evolve": ("sandbox.commands.evolve", "run Pareto-frontier Differential Evolution"),
    "view": ("sandbox.commands.view", "replay a genome in meshcat (HTML file or live server)"),
    "grad": ("sandbox.commands.grad", "distance and its gradient w.r.t. a genome's weights"),
    "finetune": ("sandbox.commands.finetune", "gradient fine-tuning of a genome's weights"),
    "compare": ("sandbox.commands.compare", "compare pure PDE with gradient hybrids"),
    "robustness": ("sandbox.commands.robustness", "the paper's robustness study of one controller"),
    "sweep": ("sandbox.commands.sweep", "run a grid of evolve runs (the paper's 480-run study) locally or on Ray"),
    "paper": ("sandbox.commands.paper", "every experiment of the paper and a report with a verdict per claim"),
    "readings": ("sandbox.commands.readings", "the study of the readings that decide between a push and a gait"),
    "transfer": ("sandbox.commands.transfer", "re-simulate a genome or a run's front in MuJoCo and compare the engines"),
    "convergence": ("sandbox.commands.convergence", "the reference motions at every physics step, in the sandbox and MuJoCo"),
    "gait": ("sandbox.commands.gait", "a controller's gait card: footfalls, legs and the gait criterion's verdict"),
    "sensitivity": ("sandbox.commands.sensitivity", "the study of the constants the paper does not give (motors, step, contact)"),
}


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        # no abbreviations: --gen would silently mean --generations, and a new option starting the
        # same way would change what an old command line means
        super().__init__(*args, **{"allow_abbrev": False, **kwargs})

    def error(self, message):  # one line, exit 2, as for every other bad input
        # main() prefixes "sandbox: error: "; a subcommand's parser adds its own name ("evolve: ...")
        command = self.prog.removeprefix("sandbox").strip()
        message += _suggestion(self, message)
        raise UsageError(f"{command}: {message}" if command else message)


def _options(parser: argparse.ArgumentParser) -> list[str]:
    """Every long option of `parser` and of its subcommands' parsers (only the running one has any
    beyond --help: `build_parser` adds the arguments of that command alone)."""
    found = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            found += [o for sub in action.choices.values() for o in _options(sub)]
        found += [o for o in action.option_strings if o.startswith("--")]
    return found


def _suggestion(parser: argparse.ArgumentParser, message: str) -> str:
    """'; did you mean --seed?' for an unrecognized --seeed, from the nearest known options."""
    if not message.startswith("unrecognized arguments:"):
        return ""
    known = sorted(set(_options(parser)))
    words = [w.split("=", 1)[0] for w in message.split(":", 1)[1].split() if w.startswith("--")]
    near = [m for w in words for m in _nearest(w, known)]
    return f"; did you mean {' or '.join(dict.fromkeys(near))}?" if near else ""


def _nearest(word: str, known: list[str]) -> list[str]:
    """The options `word` abbreviates (at most two), else the one closest in spelling."""
    longer = [o for o in known if o.startswith(word)]
    return longer[:2] if longer else difflib.get_close_matches(word, known, n=1, cutoff=0.75)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    parser = _Parser(prog="sandbox", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, (module_name, help_text) in COMMANDS.items():
        command = sub.add_parser(name, help=help_text, description=help_text)
        if only is None or only == name:
            importlib.import_module(module_name).add_arguments(command)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    only = next((a for a in argv if not a.startswith("-")), None)
    try:
        if only not in COMMANDS:
            only = None if not argv or argv[0].startswith("-") else "__none__"
        args = build_parser(only).parse_args(argv)
        if args.command is None:
            build_parser("__none__").print_help()
            return 2
        return int(importlib.import_module(COMMANDS[args.command][0]).run(args) or 0)
    except UsageError as exc:
        print(f"sandbox: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sandbox: interrupted", file=sys.stderr)
        return 130
    except OSError as exc:  # a write outside sandbox.files (a lock file, a directory) on a full disk
        if exc.errno not in NO_ROOM:
            raise
        print(f"sandbox: error: cannot write {exc.filename or exc.filename2 or 'an output'}: {exc.strerror}",
              file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
