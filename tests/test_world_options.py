"""Every list of world options is read from the SimConfig declarations (sandbox.sim.world_options):
the model's, the world sets', MuJoCo's, the bounds, the command line and the docs table; and a
new option declared the same way appears in each of them (the contributor experiment)."""

import argparse
import dataclasses
import pathlib

import pytest

from sandbox import cli
from sandbox.errors import UsageError
from sandbox.sim import config, model, mujoco_engine, world_options, worlds
from sandbox.sim.config import SimConfig
from sandbox.sim.world_options import names, world_option

DOC = pathlib.Path(__file__).resolve().parent.parent / "docs" / "reference" / "commands.md"


def test_the_docs_table_is_the_declarations():
    """docs/reference/commands.md's world-option table is what scripts/world_options_table.py writes."""
    text = DOC.read_text(encoding="utf-8")
    assert world_options.with_table(text, SimConfig) == text, "run scripts/world_options_table.py"


def test_a_docs_table_that_differs_from_the_declarations_is_seen():
    text = DOC.read_text(encoding="utf-8")
    stale = text.replace("| `--friction` | `friction` | `20` |", "| `--friction` | `friction` | `21` |")
    assert stale != text and world_options.with_table(stale, SimConfig) == text
    with pytest.raises(ValueError, match="no world-option table"):
        world_options.with_table("no markers here", SimConfig)


def test_every_list_of_world_options_is_derived_from_the_declarations():
    assert model.SHARED_FIELDS == names(SimConfig, batch="shared")
    assert model.CONTACT_FIELDS == names(SimConfig, kernel="contact")
    assert model.SCALAR_FIELDS == names(SimConfig, kernel="scalar") + model.CONTACT_FIELDS
    assert model.WORLD_FIELDS == names(SimConfig, kernel="world") == ("friction",)
    assert worlds.PER_WORLD == names(SimConfig, batch="per_world")
    assert mujoco_engine.REPRODUCED == names(SimConfig, mujoco="rebuilt")
    assert mujoco_engine.ENGINE_OWN == names(SimConfig, mujoco="own") == ("integrator",)
    assert config.WORLD_BOUNDS == world_options.bounds(SimConfig)
    # each field is shared, per world or of the start state, exactly one of them
    every = [f.name for f in dataclasses.fields(SimConfig)]
    assert sorted(model.SHARED_FIELDS + worlds.PER_WORLD + names(SimConfig, batch="start")) == sorted(every)


def test_the_kernel_has_a_member_for_every_field_copied_into_it_by_name():
    copied = set(model.SCALAR_FIELDS) - set(model.CONTACT_FIELDS) | set(model.WORLD_FIELDS)
    assert copied <= set(model.Model.vars)
    assert set(model.CONTACT_FIELDS) <= set(model.Contact.vars)


def test_the_command_line_has_one_option_per_declared_help_and_fills_the_field():
    parser = argparse.ArgumentParser()
    config.add_sim_arguments(parser)
    flags = {a.option_strings[0] for a in parser._actions if a.dest != "help"}
    assert flags == {config.option_name(name) for name in world_options.cli_names(SimConfig)}
    args = parser.parse_args(["--gravity", "moon", "--mass-scale", "torso=2", "--disable-leg", "fr",
                              "--disable-leg", "BL", "--touch", "contact", "--sensor-delay", "2"])
    sim = config.sim_config_from_args(args)
    assert (sim.gravity, sim.mass_scale, sim.disabled_legs) == (1.62, (("torso", 2.0),), ("FR", "BL"))
    assert (sim.touch, sim.sensor_delay) == ("contact", 2)


def test_each_help_names_the_fields_own_default():
    """The help of an option that names its default says the field's (not the first choice)."""
    parser = argparse.ArgumentParser()
    config.add_sim_arguments(parser)
    helps = {a.dest: a.help for a in parser._actions}
    assert helps["touch"].endswith("(default force)") and helps["hidden_activation"].endswith("(default tanh)")
    assert "(default 20)" in helps["friction"] and "(default 8)" in helps["substeps"]


def test_a_declaration_with_a_misspelt_or_contradictory_value_fails_at_once():
    with pytest.raises(ValueError, match="'per-world' is not one of"):
        world_option(0.0, "wind", batch="per-world")
    with pytest.raises(ValueError, match="kernel 'scalar' does not go with batch 'per_world'"):
        world_option(0.0, "wind", batch="per_world", kernel="scalar")


def test_a_condition_changes_exactly_the_per_world_settings():
    condition = worlds.Condition("c", "file", gravity=1.62, disabled_legs=("FR",))
    assert (condition.gravity, condition.friction, condition.mass_scale) == (1.62, None, ())
    assert condition.to_dict() == {"name": "c", "gravity": 1.62, "disabled_legs": ["FR"]}
    assert condition == worlds.Condition("c", "file", disabled_legs=("FR",), gravity=1.62, friction=None)
    base = SimConfig(disabled_legs=("FR",), mass_scale=(("torso", 2.0),))
    world = worlds.Condition("c", "file", disabled_legs=("FR", "BL"), mass_scale=(("legs", 2.0),)).apply(base)
    assert world.disabled_legs == ("FR", "BL") and world.mass_scale == (("torso", 2.0), ("legs", 2.0))
    with pytest.raises(TypeError, match="not substeps"):
        worlds.Condition("c", "file", substeps=4)


def test_a_world_file_may_set_every_per_world_setting(tmp_path):
    values = {"gravity": '"moon"', "friction": "5", "mass_scale": "{torso = 2}", "disabled_legs": '["fr"]',
              "motor_torque_scale": "0.5"}
    assert set(values) == set(worlds.PER_WORLD)
    path = tmp_path / "w.toml"
    path.write_text("[[world]]\n" + "".join(f"{k} = {v}\n" for k, v in values.items()))
    (world,) = worlds.load_world_set(str(path)).configs(SimConfig())
    assert (world.gravity, world.friction, world.mass_scale, world.disabled_legs, world.motor_torque_scale) == (
        1.62, 5.0, (("torso", 2.0),), ("FR",), 0.5)


@dataclasses.dataclass(frozen=True)
class Windy(SimConfig):
    """The contributor experiment: a horizontal wind per world, declared as every option is."""

    wind: float = world_option(0.0, "horizontal force on the torso along +x", unit="N", sign="non_negative",
                               bounds=(0.0, 1.0e3), batch="per_world", kernel="world",
                               help="wind force [N] on the torso (default {default}: still air)")


def test_a_new_declared_option_appears_in_every_derived_list():
    """Its field alone puts it in the kernel's per-world arrays, the world-set keys, the bounds,
    the checks, the command line and the docs table; MuJoCo refuses it unless it says otherwise."""
    assert "wind" in names(Windy, batch="per_world") and "wind" in names(Windy, kernel="world")
    assert "wind" not in names(Windy, batch="shared") and "wind" not in names(Windy, mujoco="rebuilt")
    assert world_options.bounds(Windy)["wind"] == (0.0, 1.0e3)
    parser = argparse.ArgumentParser()
    world_options.add_arguments(parser, Windy)
    (action,) = [a for a in parser._actions if a.dest == "wind"]
    assert action.option_strings == ["--wind"] and action.type is float
    assert action.help.endswith("(default 0: still air)")
    changes = world_options.changes_from_args(parser.parse_args(["--wind", "3", "--friction", "5"]), Windy)
    assert Windy(**changes).wind == 3.0 and Windy(**changes).friction == 5.0
    assert "| `--wind` | `wind` | `0` | [0, 1000] | N | per world | refused |" in world_options.table(Windy)


def test_a_new_declared_option_is_checked_by_the_one_validator():
    with pytest.raises(UsageError, match=r"^wind must be a non-negative number \[N\], got -1$"):
        Windy(wind=-1.0)
    with pytest.raises(UsageError, match=r"^wind must be in \[0, 1000\], got 2000$"):
        Windy().replace(wind=2000.0)
    with pytest.raises(UsageError, match=r"^wind must be a finite number"):
        Windy(wind="strong")


def test_sweep_takes_the_world_options_as_every_cells_world(tmp_path):
    """sandbox sweep --friction 5: each cell evolves in that world, checked and named as for evolve."""
    from sandbox.commands import sweep
    from sandbox.studies.sweep.grid import cell_evolve_config, load_grid

    grid = tmp_path / "g.toml"
    grid.write_text("seeds = 1\n[grid]\ncrossover = [0.1, 0.5]\n")
    parser = cli.build_parser("sweep")
    args = parser.parse_args(["sweep", "--grid", str(grid), "--friction", "5", "--mass-scale", "torso=2",
                              "--disable-leg", "fr", "--out", str(tmp_path / "s")])
    cells = load_grid(str(grid), sweep._world_axes(args)).cells()
    assert [c.name for c in cells] == ["crossover=0.1_seed=0", "crossover=0.5_seed=0"]  # names unchanged
    sim = cell_evolve_config(cells[0], threads=1).sim
    assert (sim.friction, sim.mass_scale, sim.disabled_legs) == (5.0, (("torso", 2.0),), ("FR",))


def _one_line_refusal(capsys, tmp_path, argv) -> str:
    out = tmp_path / "s"
    assert cli.main(["sweep", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and not out.exists(), err
    return err


def test_a_bad_world_option_of_sweep_is_one_line_naming_it_before_any_file(tmp_path, capsys):
    err = _one_line_refusal(capsys, tmp_path, ["--grid", "paper", "--drop-height", "-1"])
    assert "--drop-height must be a non-negative number [m], got -1" in err


def test_a_world_option_of_sweep_that_a_grid_axis_sets_is_refused_by_its_name(tmp_path, capsys):
    grid = tmp_path / "g.toml"
    grid.write_text("seeds = 1\n[grid]\ndrop_height = [0.1]\n")
    err = _one_line_refusal(capsys, tmp_path, ["--grid", str(grid), "--drop-height", "1"])
    assert "the grid has a drop_height axis; --drop-height would override it" in err
