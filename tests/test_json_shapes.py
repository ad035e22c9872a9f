"""Every JSON the sandbox reads back is checked for shape: a file of another shape (an empty
object, an array, a field of the wrong type) is one line naming the file, never a traceback."""

import json

import pytest

from sandbox import files
from sandbox.errors import UsageError
from sandbox.evolution.evolve import RUN_SHAPE
from sandbox.studies import sensitivity
from sandbox.studies.paper import evidence

GOOD_RUN = {"config": {"steps": 5, "threads": 1, "method": "pde"}, "evaluations": 3, "wall_seconds": None,
            "front": [{"hidden_units": 2, "distance": 1.5, "genome": "genomes/000001.npz"}],
            "history": [{"best_distance": 1.5, "hypervolume": 2.0}]}


def bad(content, **changes):
    return {**content, **changes}


@pytest.mark.parametrize("content,problem", [
    ([], "the whole is list, not an object"),
    ({}, "the whole has no config"),
    (bad(GOOD_RUN, front=[]), "front is not an array of at least 1 items"),
    (bad(GOOD_RUN, history="x"), "history is not an array"),
    (bad(GOOD_RUN, evaluations=True), "evaluations is bool, not int"),
    (bad(GOOD_RUN, front=[{"hidden_units": 2, "distance": "far", "genome": "g"}]), "front[0].distance is str"),
    (bad(GOOD_RUN, config={"steps": 5, "threads": 1}), "config has no method"),
])
def test_a_run_file_of_another_shape_is_one_line_naming_it(tmp_path, content, problem):
    path = tmp_path / "run.json"
    path.write_text(json.dumps(content))
    with pytest.raises(UsageError) as caught:
        files.read_json(path, "run file", RUN_SHAPE)
    assert str(path) in str(caught.value) and problem in str(caught.value) and "\n" not in str(caught.value)


def test_a_run_file_the_sandbox_wrote_passes(tmp_path):
    (tmp_path / "run.json").write_text(json.dumps(GOOD_RUN))
    assert files.read_json(tmp_path / "run.json", "run file", RUN_SHAPE) == GOOD_RUN


@pytest.mark.parametrize("content", [[1], {"steps": 5}, {"steps": 5, "members": []},
                                     {"steps": 5, "members": [{"hidden_units": 1, "distance": 2.0}]}])
def test_the_papers_stage_files_are_checked(tmp_path, content):
    (tmp_path / "typical.json").write_text(json.dumps(content))
    with pytest.raises(UsageError, match="typical.json"):
        evidence.members(tmp_path, "typical")


@pytest.mark.parametrize("content", [[1], {}, {"seed": 0, "best_distance": None, "zero_unit_distance": None,
                                               "wall_seconds": 1.0}])
def test_a_sensitivity_cell_is_checked(tmp_path, content):
    (tmp_path / "cell.json").write_text(json.dumps(content))
    with pytest.raises(UsageError, match="cell.json"):
        files.read_json(tmp_path / "cell.json", "cell", sensitivity.CELL_SHAPE)
