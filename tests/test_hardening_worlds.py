"""One validator for a world, wherever it is read: the Python constructor, a genome's `sim`, a
run.json, a TOML world set, a sweep grid and the command line refuse the same values in one line
(a `UsageError`, never another exception), and a file cannot choose the creature: a genome or a
run records its world, not its body, and a user's MJCF is bounded like the world options.

The property-based tests (hypothesis) throw arbitrary values at the validator and at the parsers
of world sets, objectives, aggregates and genome files."""

import dataclasses
import json
import math
import pathlib
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings, strategies as st

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.genome import load_genome
from sandbox.sim.genome_files import load_genome_world
from sandbox.sim import config as sim_config
from sandbox.sim.config import FLOAT32_MAX, FLOAT32_TINY, WORLD_BOUNDS, SimConfig, recorded_world
from sandbox.sim.morphology import DEFAULT_MJCF, MJCF_BOUNDS, MorphologyError, load_morphology
from sandbox.sim.objectives import Objective
from sandbox.sim.worlds import Aggregate, load_world_set
from sandbox.studies.sweep.grid import parse_grid

ROOT = pathlib.Path(__file__).resolve().parents[1]
CHAMPION = ROOT / "assets" / "champion.npz"
FIELDS = {f.name: f.type for f in dataclasses.fields(SimConfig)}
PROPERTY = settings(max_examples=150, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow,
                                                                           HealthCheck.function_scoped_fixture])


def one_error_line(capsys) -> str:
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and err[0].startswith("sandbox: error: "), err
    return err[0]


def heavy_mjcf(path: pathlib.Path, mass="1e30", forcerange="-1e30 1e30") -> pathlib.Path:
    """The shipped creature with a torso of `mass` kg and motors of `forcerange` N m."""
    text = (ROOT / "assets" / "quadruped.xml").read_text()
    text = text.replace('<geom name="torso" size="2 2 0.5" mass="1"', f'<geom name="torso" size="2 2 0.5" mass="{mass}"')
    text = text.replace('forcerange="-30 30"', f'forcerange="{forcerange}"')
    path.write_text(text)
    return path


# -- the creature: a genome file cannot choose it; a user's MJCF is bounded -------------------------

def test_a_genome_that_names_another_mjcf_replays_in_the_shipped_creature(tmp_path):
    mjcf = heavy_mjcf(tmp_path / "heavy.xml")
    champion = load_genome(CHAMPION)
    path = tmp_path / "g.npz"
    with np.load(CHAMPION) as data:
        world = json.loads(str(data["sim"]))
    np.savez(path, w_ih=champion.w_ih[0], w_ho=champion.w_ho[0], rho=champion.rho[0],
             sim=np.array(json.dumps({**world, "mjcf": str(mjcf), "friction": 5.0})))
    replayed = load_genome_world(path)
    assert replayed.mjcf == DEFAULT_MJCF and replayed.friction == 5.0  # its world kept, its body not


def test_a_run_json_that_names_another_mjcf_is_read_with_the_shipped_creature(tmp_path):
    assert recorded_world({"mjcf": "/etc/passwd", "gravity": 1.62, "integrator": "implicit"}) == SimConfig(gravity=1.62)


@pytest.mark.parametrize("mass, forcerange, pattern", [
    ("1e30", "-30 30", r"torso's body_mass 1e\+30 is outside \[0.01, 100\]"),
    ("1", "-1e30 1e30", r"FL_hip's motor_tau_max 1e\+30 is outside"),
    ("nan", "-30 30", r"torso's body_mass nan is outside"),
])
def test_an_mjcf_beyond_the_bounds_is_refused_by_name(tmp_path, mass, forcerange, pattern):
    with pytest.raises(MorphologyError, match=pattern):
        load_morphology(heavy_mjcf(tmp_path / "bad.xml", mass, forcerange))


def test_the_shipped_creature_lies_within_the_mjcf_bounds():
    morphology = load_morphology()
    for field, (low, high) in MJCF_BOUNDS.items():
        values = np.asarray(getattr(morphology, field))
        assert np.all((values >= low) & (values <= high)), field


@pytest.mark.parametrize("name", ["heavy", "passwd", "directory", "missing"])
def test_mjcf_on_the_command_line_is_checked_before_any_work(tmp_path, capsys, name):
    mjcf = {"heavy": str(heavy_mjcf(tmp_path / "heavy.xml")), "passwd": "/etc/passwd", "directory": str(tmp_path),
            "missing": str(tmp_path / "none.xml")}[name]
    assert cli.main(["rollout", "--mjcf", mjcf, "--steps", "10"]) == 2
    assert f"--mjcf {mjcf!r} is not a creature the simulator supports" in one_error_line(capsys)


def test_a_sweep_grid_whose_mjcf_axis_names_a_bad_file_is_refused_when_read():
    with pytest.raises(UsageError, match="mjcf '/etc/passwd' is not a creature"):
        parse_grid('seeds = 1\n[grid]\nmjcf = ["/etc/passwd"]\n')


# -- one validator: examples that were tracebacks or were accepted ----------------------------------

BAD_SETTINGS = [
    ({"friction": 10**400}, "friction must be a finite number"),
    ({"ground": [1]}, "ground must be true or false"),
    ({"motors": "no"}, "motors must be true or false"),
    ({"mass_scale": [["torso"]]}, "mass_scale must be"),
    ({"mass_scale": "torso=2"}, "mass_scale must be"),
    ({"mass_scale": [["torso", "two"]]}, "mass_scale must be"),
    ({"mass_scale": [[1, 2.0]]}, "mass_scale must be"),
    ({"disabled_legs": "FR"}, "disabled_legs must be"),
    ({"disabled_legs": [7]}, "disabled_legs must be"),
    ({"substeps": True}, "substeps must be an integer"),
    ({"substeps": 8.0}, "substeps must be an integer"),
    ({"gravity": "9.81"}, "gravity must be a finite number"),
    ({"touch": None}, "touch must be text"),
    ({"motor_torque_scale": 1e30}, r"motor_torque_scale must be in \[0.001, 1000\], got 1e\+30"),
    ({"control_dt": 1e-30}, r"control_dt must be in \[0.0001, 1\], got 1e-30"),
    ({"friction": 1e39}, r"friction must be in \[0, 10000\], got 1e\+39"),
    ({"drop_height": 100.0001}, r"drop_height must be in \[0, 100\], got 100.0001"),
]


@pytest.mark.parametrize("change, pattern", BAD_SETTINGS, ids=[next(iter(c)) + str(k) for k, (c, _) in
                                                               enumerate(BAD_SETTINGS)])
def test_the_constructor_and_a_recorded_world_refuse_alike(change, pattern):
    with pytest.raises(UsageError, match=pattern):
        SimConfig(**{k: tuple(map(tuple, v)) if k == "mass_scale" and isinstance(v, list) else v
                     for k, v in change.items()})
    with pytest.raises(UsageError, match=pattern):
        SimConfig.from_dict(change)


def test_a_genome_whose_sim_holds_a_bad_world_is_one_line(tmp_path, capsys):
    champion = load_genome(CHAMPION)
    path = tmp_path / "g.npz"
    np.savez(path, w_ih=champion.w_ih[0], w_ho=champion.w_ho[0], rho=champion.rho[0],
             sim=np.array(json.dumps({"friction": 10**400, "ground": [1]})))
    assert cli.main(["rollout", "--genome", str(path)]) == 2
    assert re.search(r"genome file .*g\.npz: entry sim: friction must be a finite number", one_error_line(capsys))


def test_the_command_line_names_its_option_with_the_value_in_full(capsys):
    assert cli.main(["rollout", "--drop-height", "100.0001"]) == 2
    assert one_error_line(capsys).endswith("--drop-height must be in [0, 100], got 100.0001")


@pytest.mark.parametrize("table, pattern", [
    ('gravity = "pluto"', r"world set .*w\.toml: world 'world 1': gravity must be a number or one of"),
    ("friction = " + "9" * 400, r"world set .*w\.toml: world 'world 1': friction must be a finite number"),
    ("motor_torque_scale = 1e30", r"world set .*w\.toml: world 'world 1': motor_torque_scale must be in"),
    ("mass_scale = {torso = 1e-30}", r"world set .*w\.toml: world 'world 1': mass_scale gives torso"),
])
def test_a_world_set_file_names_itself_and_the_world(tmp_path, table, pattern):
    (tmp_path / "w.toml").write_text(f"[[world]]\n{table}\n")
    with pytest.raises(UsageError, match=pattern):
        load_world_set(str(tmp_path / "w.toml"))


@pytest.mark.parametrize("spec", ["random: 2", "random:+2", "random:1_0", "random:02", "random:" + "9" * 5000])
def test_random_world_sets_take_a_plain_count_only(spec):
    with pytest.raises(UsageError, match="random:N needs a count N"):
        load_world_set(spec)


# -- property-based: whatever comes in, a world or one UsageError ---------------------------------

ANY = st.one_of(st.none(), st.booleans(), st.integers(min_value=-10**500, max_value=10**500),
                st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
                st.lists(st.one_of(st.text(max_size=4), st.floats(), st.integers()), max_size=3),
                st.lists(st.lists(st.one_of(st.text(max_size=6), st.floats(), st.integers()), max_size=3), max_size=2),
                st.sampled_from(["FR", "torso", "box", "cone", "force", "tanh", "moon"]))
NEAR = st.one_of(ANY, st.floats(min_value=-1e4, max_value=1e5), st.sampled_from([0, 1, 8, 0.5, 2.0, 1e-39, 3.5e38]))
SETTINGS_DICT = st.dictionaries(st.sampled_from(sorted(FIELDS)), NEAR, max_size=4)


def _check_accepted(cfg: SimConfig) -> None:
    """What an accepted world guarantees the simulator: every float finite, in float32 and in bounds."""
    for name, kind in FIELDS.items():
        value = getattr(cfg, name)
        if kind == "float":
            assert not isinstance(value, bool) and math.isfinite(value)
            assert value == 0 or FLOAT32_TINY <= abs(value) <= FLOAT32_MAX
        if kind == "int":
            assert isinstance(value, int) and not isinstance(value, bool)
        if kind == "bool":
            assert isinstance(value, bool)
    for name, (low, high) in WORLD_BOUNDS.items():
        assert low <= getattr(cfg, name) <= high


@PROPERTY
@given(SETTINGS_DICT)
def test_any_recorded_world_is_a_checked_world_or_one_usage_error(data):
    try:
        cfg = SimConfig.from_dict(data)
    except UsageError as exc:
        assert "\n" not in str(exc)
        return
    _check_accepted(cfg)
    assert SimConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg  # it round-trips


@PROPERTY
@given(SETTINGS_DICT)
def test_the_constructor_and_from_dict_agree_on_every_value(data):
    def verdict(make):
        try:
            return make()
        except UsageError:
            return "refused"

    direct = {k: tuple(tuple(p) if isinstance(p, list) else p for p in v) if k in ("mass_scale", "disabled_legs")
              and isinstance(v, list) else v for k, v in data.items()}
    by_constructor = verdict(lambda: SimConfig(**direct))
    by_file = verdict(lambda: SimConfig.from_dict(data))
    assert (by_constructor == "refused") == (by_file == "refused")
    if by_file != "refused":
        _check_accepted(by_constructor)


@PROPERTY
@given(st.sampled_from(["friction", "gravity", "drop_height", "contact_smoothing", "friction_reference_load",
                        "clock_frequency"]), st.floats(allow_nan=True, allow_infinity=True))
def test_the_command_line_and_the_constructor_agree_on_a_number(field, value):
    import argparse

    parser = argparse.ArgumentParser()
    sim_config.add_sim_arguments(parser)
    box = {"friction_model": "box"} if field == "friction_reference_load" else {}
    try:
        direct = SimConfig(**{field: value, **box})
    except UsageError:
        direct = "refused"
    args = parser.parse_args([f"{sim_config.option_name(field)}={value!r}", *(["--friction-model", "box"] if box else [])])
    try:
        by_cli = sim_config.sim_config_from_args(args)
    except UsageError as exc:
        assert sim_config.option_name(field) in str(exc)  # named by its option, not its field
        by_cli = "refused"
    assert (direct == "refused") == (by_cli == "refused")


TOML_VALUE = st.one_of(st.integers(min_value=-10**30, max_value=10**30), st.floats(allow_nan=False),
                       st.booleans(), st.text(max_size=6), st.lists(st.text(max_size=3), max_size=2),
                       st.sampled_from(["moon", "pluto", '"FR"', 10**400]))


def _toml(value) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return "inf" if value == math.inf else "-inf" if value == -math.inf else repr(value)
    return json.dumps(value)


@PROPERTY
@given(st.lists(st.dictionaries(st.sampled_from(["friction", "gravity", "motor_torque_scale", "disabled_legs",
                                                 "name", "substeps", "wind"]), TOML_VALUE, max_size=3),
                min_size=0, max_size=3))
def test_any_world_set_file_is_worlds_or_one_usage_error_naming_the_file(tmp_path_factory, tables):
    path = tmp_path_factory.mktemp("w") / "w.toml"
    path.write_text("".join("[[world]]\n" + "".join(f"{k} = {_toml(v)}\n" for k, v in t.items()) for t in tables))
    try:
        worlds = load_world_set(str(path))
    except UsageError as exc:
        assert str(path) in str(exc) and "\n" not in str(exc)
        return
    for world in worlds.configs(SimConfig()):
        _check_accepted(world)


@PROPERTY
@given(st.text(max_size=30))
def test_any_objective_or_aggregate_text_parses_to_its_own_spec_or_is_refused(text):
    for parse in (Objective.parse, Aggregate.parse):
        try:
            parsed = parse(text)
        except UsageError:
            continue
        assert parse(parsed.spec) == parsed


@PROPERTY
@given(st.integers(min_value=1, max_value=3000), st.sampled_from(["last_window", "weighted_windows", "min_windows"]),
       st.integers(min_value=1, max_value=3000))
def test_an_objective_that_fits_its_episode_samples_inside_it(parameter, name, steps):
    try:
        objective = Objective.parse(f"{name}:{parameter}").check(steps)
    except UsageError:
        return
    path = objective.path_steps(steps)
    assert path[0] == 0 and path[-1] == steps and all(1 <= c <= steps for c in path[1:-1])


ARRAY = st.one_of(
    st.builds(lambda shape, fill: np.full(shape, fill), st.tuples(st.integers(0, 17), st.integers(0, 17)),
              st.floats(allow_nan=True, allow_infinity=True)),
    st.builds(lambda n, fill: np.full(n, fill), st.integers(0, 17), st.sampled_from([0, 1, 2, 0.5, -1])),
    st.builds(lambda shape: np.zeros(shape, dtype=np.float64), st.tuples(st.integers(0, 3), st.integers(0, 3),
                                                                          st.integers(0, 3))),
    st.sampled_from([np.array("text"), np.array([1 + 2j]), np.zeros((13, 15), dtype=np.float16)]))


@PROPERTY
@given(st.dictionaries(st.sampled_from(["w_ih", "w_ho", "rho", "w_io", "w_ch", "w_co"]), ARRAY, max_size=6))
def test_any_genome_file_is_a_checked_genome_or_one_usage_error(tmp_path_factory, arrays):
    path = tmp_path_factory.mktemp("g") / "g.npz"
    np.savez(path, **arrays)
    try:
        genome = load_genome(path)
    except UsageError as exc:
        assert "\n" not in str(exc)
        return
    assert genome.finite.all() and genome.w_ih.dtype == np.float32 and set(np.unique(genome.rho)) <= {0, 1}


@PROPERTY
@given(st.sampled_from(["friction", "gravity", "motors", "substeps", "mass_scale", "control_dt", "drop_height",
                        "motor_torque_scale", "disabled_legs", "touch", "sensor_delay"]),
       st.lists(st.one_of(TOML_VALUE, st.dictionaries(st.sampled_from(["torso", "legs", "wings"]), TOML_VALUE,
                                                       max_size=2)), min_size=1, max_size=2))
@example("friction", [10**400])  # a traceback once (OverflowError), and rare among the draws
@example("mass_scale", [{"torso": "x"}])
def test_any_sweep_grid_axis_of_a_world_setting_is_checked_cells_or_one_usage_error(name, values):
    from sandbox.studies.sweep.grid import cell_evolve_config

    def toml(value):
        if isinstance(value, dict):
            return "{" + ", ".join(f"{k} = {_toml(v)}" for k, v in value.items()) + "}"
        return _toml(value)

    text = f"seeds = 1\n[grid]\n{name} = [{', '.join(toml(v) for v in values)}]\n"
    try:
        grid = parse_grid(text)
    except UsageError as exc:
        assert "\n" not in str(exc)
        return
    for cell in grid.cells():
        _check_accepted(cell_evolve_config(cell, threads=1).sim)
