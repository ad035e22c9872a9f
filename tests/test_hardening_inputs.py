"""Inputs that used to cost minutes or crash ordinary commands: a genome file is judged by its
arrays' headers before any array is read, bench checks memory before its first timing, an
objective's window may span the whole episode, and the refusals that come before any work."""

import io
import re
import pathlib
import zipfile

import numpy as np
import pytest

from sandbox import cli
from sandbox.commands import bench
from sandbox.errors import UsageError
from sandbox.genome import load_genome

CHAMPION = pathlib.Path(__file__).resolve().parents[1] / "assets" / "champion.npz"


def one_error_line(capsys) -> str:
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip() and not line.startswith("Warp ")]
    assert len(err) == 1 and err[0].startswith("sandbox: error: "), err
    return err[0]


def npz_with_header(path: pathlib.Path, name: str, shape: tuple, arrays: dict) -> None:
    """A genome .npz whose `name` entry's header declares `shape` (float32) but holds a few bytes:
    what a file that inflates to gigabytes looks like before it is read."""
    with zipfile.ZipFile(path, "w") as archive:
        for key, value in arrays.items():
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, value)
            archive.writestr(f"{key}.npy", buffer.getvalue())
        buffer = io.BytesIO()
        np.lib.format.write_array_header_1_0(buffer, {"descr": "<f4", "fortran_order": False, "shape": shape})
        archive.writestr(f"{name}.npy", buffer.getvalue() + bytes(64))


@pytest.mark.parametrize("name, shape, pattern", [
    ("w_ih", (13, 60_000_000), r"w_ih has shape \(13, 60000000\), not \(13, 15\)"),
    ("w_ho", (40_000_000, 8), r"w_ho has shape \(40000000, 8\), not \(16, 8\)"),
    ("w_io", (12, 8, 10**7), r"w_io has shape \(12, 8, 10000000\), not \(12, 8\)"),
])
def test_a_genome_whose_array_would_inflate_is_refused_from_its_header(tmp_path, monkeypatch, name, shape, pattern):
    champion = load_genome(CHAMPION)
    arrays = {"w_ih": champion.w_ih[0], "w_ho": champion.w_ho[0], "rho": champion.rho[0]}
    arrays.pop(name, None)
    npz_with_header(tmp_path / "big.npz", name, shape, arrays)

    def no_read(*args, **kwargs):
        raise AssertionError("an array was read before its header was checked")

    monkeypatch.setattr(np.lib.format, "read_array", no_read)
    with pytest.raises(UsageError, match=pattern):
        load_genome(tmp_path / "big.npz")


def test_a_genome_whose_sim_entry_is_huge_text_is_refused_from_its_header(tmp_path):
    champion = load_genome(CHAMPION)
    np.savez(tmp_path / "g.npz", w_ih=champion.w_ih[0], w_ho=champion.w_ho[0], rho=champion.rho[0],
             sim=np.array("x" * 100_000))
    with pytest.raises(UsageError, match="entry sim is not the JSON of a world \\(text of at most 65536"):
        load_genome(tmp_path / "g.npz")


@pytest.mark.parametrize("worlds, population", [(10000, 3000), (30000, 3000)])
def test_bench_refuses_a_batch_that_does_not_fit_before_it_times_anything(monkeypatch, capsys, worlds, population):
    def timed(*args, **kwargs):
        raise AssertionError("benchmarked before the memory check")

    monkeypatch.setattr(bench, "bench_forward", timed)
    assert cli.main(["bench", "--worlds", str(worlds), "--population", str(population)]) == 2
    assert re.search(r"would need about|random:N needs a count", one_error_line(capsys))



@pytest.mark.parametrize("spec", ["last_window:100", "last_window"])
def test_a_last_window_as_long_as_the_episode_scores_the_episodes_displacement(spec):
    from sandbox.sim.objectives import Objective
    from sandbox.sim.rollout import evaluate_genomes

    champion = load_genome(CHAMPION)
    windowed = evaluate_genomes(champion, steps=100, objective=Objective.parse(spec))
    plain = evaluate_genomes(champion, steps=100)
    assert windowed.valid.all() and windowed.distance[0] > 0.1
    np.testing.assert_allclose(windowed.distance, plain.distance, rtol=1e-5)


def test_a_comparison_of_one_method_named_twice_is_refused_before_any_file(tmp_path, capsys):
    assert cli.main(["compare", "--methods", "pde,pde", "--seeds", "1", "--out", str(tmp_path / "c")]) == 2
    assert "method pde is named twice" in one_error_line(capsys)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("host", ["999.1.1.1", "1.2.3", "192.0.2.1", "::99"])
def test_view_serve_on_an_address_this_machine_lacks_is_refused_at_once(capsys, host):
    import time

    start = time.perf_counter()
    assert cli.main(["view", str(CHAMPION), "--serve", "--host", host, "--steps", "10"]) == 2
    assert f"--host {host}" in one_error_line(capsys) and time.perf_counter() - start < 5


@pytest.mark.parametrize("given", ["", ",", " , "])
def test_readings_with_an_empty_subset_is_refused_not_the_whole_study(tmp_path, capsys, given):
    assert cli.main(["readings", "--readings", given, "--tiny", "--out", str(tmp_path / "r")]) == 2
    assert "names no reading" in one_error_line(capsys) and list(tmp_path.iterdir()) == []


def test_a_plugin_that_exits_while_loading_is_named_and_skipped(tmp_path, monkeypatch):
    from importlib.metadata import EntryPoint

    from sandbox.evolution import methods

    (tmp_path / "exiting_plugin.py").write_text("import sys\nsys.exit(0)\n")
    (tmp_path / "broken_plugin.py").write_text("raise ImportError('no such dependency')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    points = [EntryPoint("exiting", "exiting_plugin:Method", methods.ENTRY_POINT_GROUP),
              EntryPoint("broken", "broken_plugin:Method", methods.ENTRY_POINT_GROUP),
              EntryPoint("pde", "sandbox.evolution.methods.random_search:RandomSearch", methods.ENTRY_POINT_GROUP)]
    monkeypatch.setattr(methods, "entry_points", lambda group: points if group == methods.ENTRY_POINT_GROUP else [])
    lines = []
    assert methods.installed_methods(warn=lines.append) == {}
    assert len(lines) == 3 and all(line.startswith("sandbox: warning: method plugin ") and
                                   line.endswith("; going on without it") for line in lines)
    assert "'exiting' (exiting_plugin:Method)" in lines[0] and "SystemExit" in lines[0]
    assert "no such dependency" in lines[1] and "is not a Method subclass" in lines[2]
