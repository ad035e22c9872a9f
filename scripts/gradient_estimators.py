"""The gradient-estimator diagnostics of docs/studies/estimators.md: cosine to a 2000-pair zeroth-order
reference against cost, at random, evolved and champion genomes, horizons 20 to 500 steps.

    .venv/bin/python scripts/gradient_estimators.py --out runs/estimators            # a few minutes
    .venv/bin/python scripts/gradient_estimators.py --size tiny --out runs/est-tiny  # seconds

DIR (new or empty; built in a temporary sibling and renamed when complete): study.json (the
settings, every row, the versions), study.md (the table), study.png (the plot).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time

from sandbox.errors import UsageError
from sandbox.options import add_threads_argument


def main(argv=None) -> int:
    from sandbox.studies import estimator_study
    from sandbox import files

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", choices=("full", "tiny"), default="full")
    add_threads_argument(parser, 2)
    parser.add_argument("--out", required=True, metavar="DIR")
    args = parser.parse_args(argv)
    try:
        files.check_output_dir(args.out)
        base = estimator_study.EstimatorStudyConfig() if args.size == "full" else estimator_study.EstimatorStudyConfig.tiny()
        config = dataclasses.replace(base, threads=args.threads)
        start = time.perf_counter()
        rows = estimator_study.study(config)
        wall = time.perf_counter() - start
        with files.atomic_dir(args.out) as tmp:
            files.write_json(tmp / "study.json", {"config": dataclasses.asdict(config), "rows": rows,
                                               "wall_seconds": wall, "versions": files.versions()})
            files.write_text(tmp / "study.md", estimator_study.estimator_markdown(rows, config))
            files.save_figure(estimator_study.figure(rows), tmp / "study.png", dpi=90)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"{len(rows)} rows in {wall:.0f} s; written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
