"""The test tiers. Heavy tests carry a marker (registered in pyproject.toml, `--strict-markers`):
`slow` (over a few seconds: notebooks, sweeps, kill and resume, whole studies), `browser`
(chromium), `root` (a network namespace: the Ray tests), `wheel` (builds and installs the wheel).
`pytest --fast` leaves all four out: the fast tier, a contributor's loop. CI runs every test."""

from __future__ import annotations

import os
import tempfile

FAST = "not slow and not browser and not root and not wheel"


def pytest_addoption(parser):
    parser.addoption("--fast", action="store_true",
                     help=f"the fast tier: deselect the heavy tiers (-m '{FAST}'), combined with any -m")


def pytest_configure(config):
    # checkpoints are signed with a per-user key (sandbox.checkpoint); the tests, and the commands
    # they start, use one of their own rather than create one in the user's home
    os.environ["SANDBOX_CHECKPOINT_KEY"] = os.path.join(tempfile.mkdtemp(prefix="sandbox-tests-"), "checkpoint.key")
    if config.getoption("fast"):
        given = config.option.markexpr
        config.option.markexpr = f"({given}) and {FAST}" if given else FAST
