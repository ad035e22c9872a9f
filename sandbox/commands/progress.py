"""Progress on stderr for the long commands: a tqdm bar on a terminal, one plain line per step
otherwise (a log file or CI keeps every line, with no carriage-return redraws)."""

from __future__ import annotations

import sys


class ProgressBar:
    def __init__(self, total: int | float, desc: str, unit: str = "it", stream=None):
        self.stream = stream or sys.stderr  # looked up late: tests swap sys.stderr
        self.desc, self.total = desc, total
        self.bar = None
        if self.stream.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=desc, unit=unit, file=self.stream, dynamic_ncols=True, leave=True)

    def update(self, done: int | float, status: str) -> None:
        """`done` of `total` so far; `status` the figures worth watching."""
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
            self.bar.set_postfix_str(status, refresh=True)
        else:
            self.stream.write(f"{self.desc} {done:g}/{self.total:g}  {status}\n")
            self.stream.flush()

    def note(self, line: str) -> None:
        """One line of its own above the bar (a tqdm bar is redrawn below it)."""
        if self.bar is not None:
            self.bar.write(line, file=self.stream)
        else:
            self.stream.write(line + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
