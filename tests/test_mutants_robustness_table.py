"""The side-by-side robustness study's plumbing, on fakes with known answers: which genome a run
directory stands for, what each controller's row records, the markdown table written out in full for
a tiny result, the frame's and heat map's labels, and the two files written."""

import json

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from sandbox.errors import UsageError  # noqa: E402
from sandbox.genome import Genomes, Scores, save_genome  # noqa: E402
from sandbox.sim.config import SimConfig  # noqa: E402
from sandbox.sim.worlds import PAPER_CONDITIONS  # noqa: E402
from sandbox.studies import robustness as rc  # noqa: E402

CONDITIONS = tuple(c for c in PAPER_CONDITIONS if c.name in ("unchanged", "friction 0", "moon"))


def genome(seed: int = 0) -> Genomes:
    return Genomes.random(np.random.default_rng(seed), 1, hidden_max=2)


def write_run(directory, distances) -> None:
    """A run directory whose front has members of these distances, genomes/K.npz each."""
    (directory / "genomes").mkdir(parents=True)
    front = []
    for k, d in enumerate(distances):
        save_genome(directory / "genomes" / f"{k}.npz", genome(k))
        front.append({"hidden_units": k, "distance": d, "genome": f"genomes/{k}.npz"})
    run = {"config": {"steps": 20, "threads": 1, "method": "pde"}, "front": front,
           "history": [{"best_distance": max(distances), "hypervolume": 1.0}], "evaluations": 8, "wall_seconds": 1.0}
    (directory / "run.json").write_text(json.dumps(run))


def test_a_run_directory_stands_for_its_farthest_front_member_and_a_file_for_itself(tmp_path):
    write_run(tmp_path / "run", [1.0, 3.0, 2.0, 3.0])
    assert rc.genome_of(str(tmp_path / "run")) == tmp_path / "run" / "genomes" / "1.npz"  # the first of equals
    assert rc.Controller("r", str(tmp_path / "run")).genome_path == tmp_path / "run" / "genomes" / "1.npz"
    assert rc.genome_of(str(tmp_path / "g.npz")) == tmp_path / "g.npz"
    (tmp_path / "run" / "run.json").write_text("{}")
    with pytest.raises(UsageError, match=f"^run file {tmp_path / 'run' / 'run.json'} is not one the sandbox wrote"):
        rc.genome_of(str(tmp_path / "run"))


class InWorlds:
    """A fake `evaluate_in_worlds`: the distances given, per controller in turn; records its calls."""

    def __init__(self, *distances):
        self.distances, self.calls = list(distances), []

    def __call__(self, genomes, worlds, steps, threads):
        assert isinstance(genomes, Genomes) and len(genomes) == 1
        self.calls.append((worlds, steps, threads))
        d = np.asarray(self.distances.pop(0), float)
        return Scores(d[None], np.array([[True, False, True]]))


def test_each_controllers_row_records_its_source_genome_world_and_validity(monkeypatch, tmp_path):
    import hashlib

    from sandbox.sim import rollout

    fake = InWorlds([0.5, 0.25, 1.0], [0.0, 1.0, 2.0])
    monkeypatch.setattr(rollout, "evaluate_in_worlds", fake)
    saved = SimConfig(gravity=3.71)
    save_genome(tmp_path / "a.npz", genome(1), sim=saved)
    save_genome(tmp_path / "b.npz", genome(2))
    result = rc.side_by_side([rc.Controller("a", str(tmp_path / "a.npz")), rc.Controller("b", str(tmp_path / "b.npz"))],
                             threads=2, conditions=CONDITIONS)
    assert result["steps"] == 5000 and result["conditions"] == ["unchanged", "friction 0", "moon"]
    a, b = result["controllers"]
    assert a["source"] == str(tmp_path / "a.npz") and a["genome"] == str(tmp_path / "a.npz")
    assert a["genome_sha256"] == hashlib.sha256((tmp_path / "a.npz").read_bytes()).hexdigest()
    assert a["world"] == saved.to_dict() and b["world"] == SimConfig().to_dict()  # each one's saved world
    assert a["valid"] == {"unchanged": True, "friction 0": False, "moon": True}
    assert a["share"] == {"unchanged": 1.0, "friction 0": 0.5, "moon": 2.0}  # an unchanged distance under 1 m
    assert a["kept"] == 2
    assert b["share"] == {"unchanged": None, "friction 0": None, "moon": None}  # no share of a standstill
    (worlds_a, steps, threads), (worlds_b, _, _) = fake.calls
    assert steps == 5000 and threads == 2
    assert [w.gravity for w in worlds_a] == [3.71, 3.71, 1.62] and [w.friction for w in worlds_a] == [20.0, 0.0, 20.0]
    assert [w.gravity for w in worlds_b] == [9.81, 9.81, 1.62]


def test_given_bases_replace_the_saved_worlds(monkeypatch, tmp_path):
    from sandbox.sim import rollout

    fake = InWorlds([1.0, 1.0, 1.0])
    monkeypatch.setattr(rollout, "evaluate_in_worlds", fake)
    save_genome(tmp_path / "a.npz", genome(1), sim=SimConfig(gravity=3.71))
    base = SimConfig(friction=5.0)
    result = rc.side_by_side([rc.Controller("a", str(tmp_path / "a.npz"))], steps=30, bases=[base],
                             conditions=CONDITIONS)
    assert result["controllers"][0]["world"] == base.to_dict()
    assert [w.friction for w in fake.calls[0][0]] == [5.0, 0.0, 5.0] and fake.calls[0][1] == 30


def test_the_first_condition_must_be_the_unchanged_world(tmp_path):
    with pytest.raises(UsageError, match="^the first condition must be the unchanged world, which the shares are of$"):
        rc.side_by_side([rc.Controller("a", str(tmp_path / "a.npz"))], conditions=CONDITIONS[1:])


def tiny_result() -> dict:
    rows = [{"label": "a", "group": None, "distance": {"unchanged": 4.0, "friction 0": 2.0, "moon": 5.0},
             "share": {"unchanged": 1.0, "friction 0": 0.5, "moon": 1.25}},
            {"label": "b", "group": "g", "distance": {"unchanged": 2.0, "friction 0": 0.0, "moon": 1.0},
             "share": {"unchanged": 1.0, "friction 0": None, "moon": 0.5}},
            {"label": "c", "group": "g", "distance": {"unchanged": 4.0, "friction 0": 0.0, "moon": 0.4},
             "share": {"unchanged": 1.0, "friction 0": None, "moon": 0.1}}]
    for r in rows:
        r["kept"] = rc.kept_count(r["share"], CONDITIONS)
    return {"steps": 500, "kept_share": rc.KEPT, "conditions": [c.name for c in CONDITIONS], "controllers": rows,
            "groups": rc.group_medians(rows, CONDITIONS)}


# written out by hand from the table's definition: a column per controller outside a group, then per
# group (its medians: moon's of 0.5 and 0.1 is 0.3; friction 0 has no share), then each member's count
TINY_TABLE = """\
500 control steps per condition; each controller's distance as a share of its distance in the unchanged world; \
a share of at least 0.5 keeps the condition.

| condition | a | g (median of 2) |
|---|---|---|
| unchanged [m] | 4.00 | 3.00 |
| friction 0 | 0.50 | - |
| moon | 1.25 | 0.30 |
| kept (of 2) | 2 | 0 |

Group g: conditions kept by each member: b 1, c 0.
"""


def test_the_markdown_table_of_a_tiny_result_in_full():
    assert rc.side_by_side_markdown(tiny_result()) == TINY_TABLE


def test_the_frame_is_indexed_by_condition_and_holds_floats():
    frame = rc.side_by_side_frame(tiny_result())
    assert frame.index.name == "condition"
    assert all(dtype == np.float64 for dtype in frame.dtypes)
    assert frame.loc["kept (of 2)", "a"] == 2.0 and np.isnan(frame.loc["friction 0", "g (median of 2)"])


def test_the_heat_maps_cells_labels_colours_and_title():
    result = tiny_result()
    ax = rc.plot_shares(result)
    try:
        frame = rc.side_by_side_frame(result).iloc[1:-1]
        for text in ax.texts:  # each value written at its own cell, centred
            j, i = text.get_position()
            value = frame.iloc[int(i), int(j)]
            assert (j, i) == (int(j), int(i)) and text.get_text() == ("-" if np.isnan(value) else f"{value:.2f}")
            assert text.get_ha() == "center" and text.get_va() == "center"
        assert sorted(t.get_position() for t in ax.texts) == [(j, i) for j in range(2) for i in range(2)]
        image = ax.get_images()[0]
        assert image.get_cmap().name == "RdYlGn" and ax.get_aspect() == "auto"
        assert (image.norm.vmin, image.norm.vcenter, image.norm.vmax) == (0.0, rc.KEPT, 2.0)
        colorbar = [a for a in ax.figure.axes if a is not ax]
        assert [a.get_ylabel() for a in colorbar] == ["distance / unchanged world's"]
        assert ax.get_title() == "500 control steps; kept: share >= 0.5"
    finally:
        plt.close(ax.figure)


def test_the_study_writes_its_record_and_result_and_the_table(tmp_path):
    result = tiny_result()
    rc.write_side_by_side(tmp_path / "out", result, {"command": "robustness a b", "steps": 1})
    written = json.loads((tmp_path / "out" / "robustness.json").read_text())
    assert written["command"] == "robustness a b" and written["steps"] == 500  # the result's own fields win
    assert written["groups"] == json.loads(json.dumps(result["groups"]))
    assert (tmp_path / "out" / "robustness.md").read_text() == TINY_TABLE
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["robustness.json", "robustness.md"]
