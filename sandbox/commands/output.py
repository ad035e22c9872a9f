"""What the commands share about their outputs: an output is checked, and its place created,
before any simulation starts; a command that wrote something ends with one line saying what
(and how to look at it)."""

from __future__ import annotations

import pathlib
import sys

from sandbox.errors import UsageError
from sandbox.files import check_output_file


def output_file(path: str, option: str, suffix: str) -> pathlib.Path:
    """Check an output file's name and place (not a directory, in a writable directory)."""
    if not path.endswith(suffix):
        raise UsageError(f"{option} must name a {suffix} file, got {path!r}")
    check_output_file(path)
    return pathlib.Path(path)


def make_place(path: pathlib.Path) -> None:
    """Create the output's parent directories now, after every check and before the work."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create the directory of {path}: {exc.strerror}") from None


def wrote(message: str, json_mode: bool = False) -> None:
    """The closing line; with --json it goes to stderr, so that stdout stays one JSON document."""
    print(message, file=sys.stderr if json_mode else sys.stdout, flush=True)


def genome_world(args, path, base=None):
    """The world to replay the genome file `path` in: `base` if given (a run's world), else the one
    saved with the file (the default world for a file without one), changed by the command line's
    world options. When they change a saved world, one line on stderr says which options override
    it, and how."""
    import dataclasses

    from sandbox.sim.genome_files import load_genome_world
    from sandbox.sim.config import option_name, sim_config_from_args

    recorded = base if base is not None else load_genome_world(path)
    sim = sim_config_from_args(args, recorded)
    if recorded is not None:
        changed = [f.name for f in dataclasses.fields(sim) if getattr(sim, f.name) != getattr(recorded, f.name)]
        if changed:
            how = "; ".join(f"{name} {_shown(getattr(recorded, name))} -> {_shown(getattr(sim, name))}" for name in changed)
            print(f"sandbox: {', '.join(option_name(n) for n in changed)} override{'s' * (len(changed) == 1)} "
                  f"the world saved with {path} ({how})", file=sys.stderr)
    return sim


def _shown(value) -> str:
    if isinstance(value, tuple):
        return ",".join("=".join(map(str, v)) if isinstance(v, tuple) else str(v) for v in value) or "none"
    return f"{value:g}" if isinstance(value, float) else str(value)
