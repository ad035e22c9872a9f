"""The Ray engine gives the same sweep.csv as the local engine, apart from the placement columns,
with a real local Ray instance. Ray binds to every interface whatever it is told, so its part runs
in a network namespace of its own with only loopback up (`unshare --net`, then `ip link set lo up`;
root), and in a PID namespace, so nothing it starts can outlive the test; inside, the test also
checks that `ray.shutdown` left no process of Ray's running (raylet, GCS server, workers)."""

import json
import os
import subprocess
import sys
import tempfile
import uuid

import pandas as pd
import pytest

from sandbox import cli

from sweep_helpers import results_table, write_grid

pytestmark = pytest.mark.root

INSIDE = """
import json, os, pathlib, subprocess, sys, time
from sandbox import cli
links = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True).stdout.split("\\n")
code = cli.main(sys.argv[1:])
def ray_processes():  # in this PID namespace every other process is Ray's
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            state = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
            if int(pid) != os.getpid() and state != "Z":  # a zombie has exited (we, PID 1, never reap it)
                found.append(pathlib.Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\\0", b" ").decode()[:80])
        except OSError:
            continue
    return found
deadline = time.monotonic() + 30
while ray_processes() and time.monotonic() < deadline:
    time.sleep(0.2)
print(json.dumps({"code": code, "links": [l.split(":")[1].strip() for l in links if l], "ray": ray_processes()}))
"""


def processes_with(marker: str) -> list[int]:
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/environ", "rb") as handle:
                if marker.encode() in handle.read():
                    found.append(int(pid))
        except OSError:
            continue
    return found


def test_ray_gives_the_local_table_in_a_loopback_only_namespace(tmp_path):
    grid = write_grid(tmp_path)
    assert cli.main(["sweep", "--grid", str(grid), "--out", str(tmp_path / "local"), "--workers", "2"]) == 0
    marker = f"SANDBOX_RAY_TEST={uuid.uuid4().hex}"
    ray_tmp = tempfile.mkdtemp(prefix="ray", dir="/tmp")  # short: Ray's socket paths must fit 107 bytes
    env = {**os.environ, "RAY_TMPDIR": ray_tmp, marker.split("=")[0]: marker.split("=")[1]}
    sweep = ["sweep", "--grid", str(grid), "--out", str(tmp_path / "ray"), "--engine", "ray", "--workers", "2"]
    result = subprocess.run(["unshare", "--net", "--pid", "--fork", "--mount-proc", "sh", "-c",
                             'ip link set lo up && exec "$0" "$@"', sys.executable, "-c", INSIDE, *sweep],
                            env=env, capture_output=True, text=True, timeout=600)
    subprocess.run(["rm", "-rf", ray_tmp])
    assert result.returncode == 0, result.stderr[-3000:]
    inside = json.loads(result.stdout.strip().splitlines()[-1])
    assert inside["links"] == ["lo"], "Ray ran with loopback only"
    assert inside["code"] == 0 and inside["ray"] == [], "ray.shutdown stopped every Ray process"
    assert processes_with(marker) == []
    table = pd.read_csv(tmp_path / "ray" / "sweep.csv", keep_default_na=False)
    assert set(table["engine"]) == {"ray"} and len(table) == 12
    assert json.loads((tmp_path / "ray" / "sweep.json").read_text())["engine"]["name"] == "ray"
    pd.testing.assert_frame_equal(results_table(tmp_path / "ray"), results_table(tmp_path / "local"))


def test_compare_cells_through_ray_equal_the_serial_ones(tmp_path):
    """`sandbox compare --engine ray` in the same loopback-only namespace: the cells of a serial run."""
    base = ["compare", "--methods", "pde,random_search", "--seeds", "2", "--budget", "1200", "--population", "4",
            "--steps", "20", "--grad-cost", "4"]
    assert cli.main([*base, "--out", str(tmp_path / "serial")]) == 0
    ray_tmp = tempfile.mkdtemp(prefix="ray", dir="/tmp")
    result = subprocess.run(["unshare", "--net", "--pid", "--fork", "--mount-proc", "sh", "-c",
                             'ip link set lo up && exec "$0" "$@"', sys.executable, "-c", INSIDE, *base,
                             "--engine", "ray", "--workers", "2", "--out", str(tmp_path / "ray")],
                            env={**os.environ, "RAY_TMPDIR": ray_tmp}, capture_output=True, text=True, timeout=600)
    subprocess.run(["rm", "-rf", ray_tmp])
    assert result.returncode == 0, result.stderr[-3000:]
    inside = json.loads(result.stdout.strip().splitlines()[-1])
    assert inside["links"] == ["lo"] and inside["code"] == 0 and inside["ray"] == []

    def cells(d):
        return {p.name: {k: v for k, v in json.loads(p.read_text()).items() if k not in ("wall_seconds", "host", "history")}
                for p in (d / "cells").glob("*.json")}

    assert len(cells(tmp_path / "serial")) == 4 and cells(tmp_path / "serial") == cells(tmp_path / "ray")
