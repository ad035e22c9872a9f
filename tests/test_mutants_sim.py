"""Small arithmetic of the simulator's helpers, each checked where a plausible slip would change it:
sustained motion is a horizontal displacement (both axes); an objective scores nothing for a
creature that blew up; random worlds are log-uniform over their ranges, rounded to three digits;
the memory check counts every genome copy and every concurrent run; a world option's bounds are
both allowed."""

import math

import numpy as np
import pytest

from sandbox.errors import UsageError
from sandbox.genome import Genomes
from sandbox.sim import footprint, memory, simulator, worlds
from sandbox.sim.config import MASS_SCALE_BOUNDS, SENSOR_DELAY_MAX, WORLD_BOUNDS, SimConfig, validate
from sandbox.sim.motion import LAST_FIFTH, LONG_STEPS, PAPER_STEPS, STILL_MOVING_M, measure_motion


# -- sustained motion

class CheckpointedSimulator:
    """A fake `Simulator` with the torso at given places at the checkpoints (500, 4000, 5000)."""

    torso = np.array([[[9.0, 9.0, 2.5], [1.0, 2.0, 2.5], [4.0, 6.0, 2.5]],  # 3-4-5: moves 5 m, 3 m along x
                      [[0.0, 0.0, 2.5], [0.0, 0.0, 2.5], [0.0, 0.3, 2.5]],  # 0.3 m along y only
                      [[0.0, 0.0, 2.5], [0.0, 0.0, 2.5], [7.0, 0.0, 2.5]]])  # moved, but invalid
    valid = np.array([True, True, False])

    def __init__(self, sim, world_count, steps, checkpoints):
        assert world_count == 3 and steps == LONG_STEPS and checkpoints == (PAPER_STEPS, *LAST_FIFTH)
        self.checkpoint_torso = self.torso
        self.checkpoint_distance = np.array([[0.5, 40.0, 50.0], [0.6, 41.0, 51.0], [0.7, 42.0, 52.0]])

    def run(self, controller, threads=1):
        return type("Batch", (), {"distance": np.array([10.0, 11.0, 0.0]), "valid": self.valid})()


def test_the_last_fifth_is_the_horizontal_displacement_on_both_axes(monkeypatch):
    from sandbox.sim import simulator

    monkeypatch.setattr(simulator, "Simulator", CheckpointedSimulator)
    g = Genomes.random(np.random.default_rng(0), 4, hidden_max=2)
    w_ih = g.w_ih.copy()
    w_ih[1, 0, 0] = np.inf  # a non-finite genome is never simulated and scores 0
    motion = measure_motion(g.replace(w_ih=w_ih))
    np.testing.assert_array_equal(motion.last_fifth, [5.0, 0.0, 0.3, 0.0])
    np.testing.assert_array_equal(motion.still_moving, [True, False, 0.3 > STILL_MOVING_M, False])
    np.testing.assert_array_equal(motion.distance_500, [0.5, 0.0, 0.6, 0.7])
    np.testing.assert_array_equal(motion.distance_5000, [10.0, 0.0, 11.0, 0.0])
    np.testing.assert_array_equal(motion.valid, [True, False, True, False])
    assert motion.valid.dtype == bool
    assert motion.member(0) == {"distance_500": 0.5, "distance_5000": 10.0, "last_fifth": 5.0, "still_moving": True}
    assert motion.member(1)["still_moving"] is False


# -- objectives and validity

class EveryoneScoresOne:
    """An objective whose score is 1 whatever the path: what an invalid creature gets is then the
    evaluator's doing alone."""

    is_distance = uses_mujoco = False

    def check(self, steps, sim=None):
        return self

    def path_steps(self, steps):
        return (0, steps // 2, steps)

    def score(self, xy):
        assert xy.shape[1:] == (3, 2)
        return np.ones(len(xy))


def test_a_creature_that_blew_up_scores_nothing_under_any_objective():
    from sandbox.sim.rollout import evaluate_genomes

    genomes = Genomes.random(np.random.default_rng(4), 3)
    fine = evaluate_genomes(genomes, 20, objective=EveryoneScoresOne())
    assert fine.valid.all() and np.all(fine.distance == 1.0)
    blown = evaluate_genomes(genomes, 20, sim=SimConfig(max_speed=1e-3), objective=EveryoneScoresOne())
    assert not blown.valid.any() and np.all(blown.distance == 0.0)


# -- random worlds

RANGES = {  # docs/reference/worlds.md and sandbox.sim.worlds: each setting's range, drawn log-uniformly
    "friction": (0.5, 20.0), "gravity": (1.3, 31.0), "mass_scale": (0.4, 2.5), "motor_torque_scale": (0.5, 2.0)}
DRAWS = 4000


@pytest.fixture(scope="module")
def drawn():
    conditions = worlds.random_conditions(DRAWS, seed=3)
    columns = {"friction": [c.friction for c in conditions], "gravity": [c.gravity for c in conditions],
               "motor_torque_scale": [c.motor_torque_scale for c in conditions],
               "mass_scale": [f for c in conditions for _, f in c.mass_scale]}
    return conditions, {k: np.array(v) for k, v in columns.items()}


def test_random_worlds_draw_every_setting_within_its_documented_range_and_fill_it(drawn):
    assert worlds.RANDOM_RANGES == RANGES
    conditions, columns = drawn
    assert all([p for p, _ in c.mass_scale] == list(worlds.MASS_PARTS) for c in conditions)
    for name, (low, high) in RANGES.items():
        values = columns[name]
        assert values.min() >= low and values.max() <= high, name
        # log-uniform: a tenth of the draws in each tenth of [log low, log high]
        counts = np.histogram(np.log(values), bins=10, range=(math.log(low), math.log(high)))[0]
        assert counts.min() > 0.7 * len(values) / 10, (name, counts)


def test_random_worlds_are_log_uniform_not_uniform(drawn):
    """Half of a log-uniform draw lies below the geometric mean of the bounds; a uniform one puts
    only (sqrt(lo hi) - lo) / (hi - lo) there (friction: 7 %)."""
    _, columns = drawn
    for name, (low, high) in RANGES.items():
        below = np.mean(columns[name] < math.sqrt(low * high))
        assert abs(below - 0.5) < 0.04, (name, below)


def test_random_worlds_keep_three_significant_digits(drawn):
    _, columns = drawn
    values = np.concatenate(list(columns.values()))
    assert all(float(f"{x:.3g}") == x for x in values)
    assert np.mean([float(f"{x:.2g}") != x for x in values]) > 0.5  # not fewer digits


def test_random_worlds_depend_on_the_seed_and_the_stream_only():
    a = worlds.random_conditions(5, seed=1)
    assert worlds.random_conditions(5, seed=1) == a
    assert worlds.random_conditions(5, seed=2) != a
    assert worlds.random_conditions(5, seed=1, stream=worlds.TEST_STREAM) != a


# -- memory checks

def test_the_genome_check_counts_every_copy_of_a_generation():
    """GENOME_COPIES is "a generous count" of the parents, children, trial batch, flat weights and
    survivors alive at once: at least those five."""
    assert footprint.GENOME_COPIES >= 5
    hidden = 15
    one = footprint.genome_bytes(hidden)
    assert one == 8 * (13 * 15 + 16 * 8 + 15)


def simulator_of(sim_expected, steps_expected, per_world=1000):
    """A fake `simulator_bytes` that checks it is asked about the run's world and episode."""
    def simulator_bytes(sim, worlds, steps):
        assert sim is sim_expected and steps == steps_expected
        return per_world * worlds
    return simulator_bytes


def test_evolution_needs_the_simulator_and_every_genome_copy(monkeypatch):
    sim = SimConfig(gravity=3.71)
    monkeypatch.setattr(footprint, "simulator_bytes", simulator_of(sim, 500))
    assert footprint.evolution_bytes(sim, 30, 500, 15) == 30_000 + footprint.GENOME_COPIES * 30 * footprint.genome_bytes(15)


def test_the_simulator_estimate_is_of_a_plain_simulator_unless_told():
    """A run's population simulator neither keeps a tape nor records every step."""
    sim = SimConfig(substeps=3)
    assert simulator.simulator_bytes(sim, 4, 21) == simulator._array_bytes(simulator.Simulator(sim, world_count=4, steps=21))


class FakeMeminfo:
    def __init__(self, text):
        self.text = text

    def __call__(self, path, encoding=None):
        import io

        assert path == "/proc/meminfo"
        if self.text is None:
            raise OSError("no /proc")
        return io.StringIO(self.text)


@pytest.mark.parametrize("meminfo, expected", [
    ("MemTotal:       1000 kB\nMemFree:     100 kB\nMemAvailable:     420 kB\n", 420 * 1024),
    ("MemTotal:       1000 kB\nMemFree:     100 kB\n", 7 * 4096),  # an old kernel: the physical memory
    (None, 7 * 4096)])  # no /proc
def test_the_available_memory_is_memavailable_else_the_physical_memory(monkeypatch, meminfo, expected):
    import os

    pages = {"SC_PHYS_PAGES": 7, "SC_PAGE_SIZE": 4096}
    monkeypatch.setattr(memory, "open", FakeMeminfo(meminfo), raising=False)
    monkeypatch.setattr(os, "sysconf", lambda name: pages[name])
    assert memory.available_bytes() == expected


def test_a_studys_cells_are_refused_one_cell_beyond_the_memory(monkeypatch):
    monkeypatch.setattr(memory, "available_bytes", lambda: 10 * memory.CELL_BYTES)
    memory.check_cells_fit(10, "ten cells")
    with pytest.raises(UsageError, match="^eleven cells would need about"):
        memory.check_cells_fit(11, "eleven cells")


@pytest.mark.parametrize("at_once", [1, 3])
def test_the_population_check_refuses_at_the_limit_of_all_runs_at_once(monkeypatch, at_once):
    """The whole run's memory (simulator and genomes) for `at_once` runs: one byte more than the
    memory is refused, the exact amount is not."""
    sim = SimConfig(gravity=3.71)
    monkeypatch.setattr(footprint, "simulator_bytes", simulator_of(sim, 500))
    population, hidden = 40, 15
    need = at_once * (1000 * population + footprint.GENOME_COPIES * population * footprint.genome_bytes(hidden))
    given = {} if at_once == 1 else {"at_once": at_once}  # one run unless told
    monkeypatch.setattr(memory, "available_bytes", lambda: need)
    footprint.check_evolution_fits(sim, population, 500, hidden, "a run", **given)
    monkeypatch.setattr(memory, "available_bytes", lambda: need - 1)
    with pytest.raises(UsageError, match="a run would need"):
        footprint.check_evolution_fits(sim, population, 500, hidden, "a run", **given)


def test_a_population_of_billions_is_refused_before_any_simulator_is_measured(monkeypatch):
    def measured(*args):
        raise AssertionError("the simulator was measured")

    monkeypatch.setattr(simulator, "_footprint", measured)
    monkeypatch.setattr(memory, "available_bytes", lambda: 1 << 40)  # 1 TiB
    population = (1 << 40) // (footprint.GENOME_COPIES * footprint.genome_bytes(15)) // 2 + 1  # half fits one run
    memory.check_fits(footprint.GENOME_COPIES * population * footprint.genome_bytes(15), "one run")
    with pytest.raises(UsageError, match="two runs would need"):
        footprint.check_evolution_fits(SimConfig(), population, 500, 15, "two runs", at_once=2)


# -- bounds: both ends allowed, a step beyond refused

@pytest.mark.parametrize("name", sorted(WORLD_BOUNDS))
def test_each_world_bound_allows_both_its_ends_and_nothing_beyond(name):
    low, high = WORLD_BOUNDS[name]
    extra = {"friction_model": "box"} if name == "friction_reference_load" else {}
    for value in (low, high):
        assert getattr(SimConfig().replace(**extra, **{name: value}), name) == value
    with pytest.raises(UsageError, match=name):
        SimConfig().replace(**extra, **{name: math.nextafter(high, math.inf)})


def test_the_mass_factor_bounds_allow_both_ends():
    low, high = MASS_SCALE_BOUNDS
    for factor in (low, high):
        assert SimConfig().replace(mass_scale=(("torso", factor),)).mass_scale == (("torso", factor),)
    for factor in (math.nextafter(low, 0.0), math.nextafter(high, math.inf)):
        with pytest.raises(UsageError, match="mass factor"):
            SimConfig().replace(mass_scale=(("torso", factor),))
    # the bound is on the product of a body's factors
    SimConfig().replace(mass_scale=(("torso", math.sqrt(high)), ("torso", math.sqrt(high))))


def test_the_integer_settings_allow_both_ends():
    for substeps in (1, 1000):
        assert validate(SimConfig(substeps=substeps)).substeps == substeps
    for substeps in (0, 1001):
        with pytest.raises(UsageError, match="substeps"):
            validate(SimConfig(substeps=substeps))
    for delay in (0, SENSOR_DELAY_MAX):
        assert validate(SimConfig(sensor_delay=delay)).sensor_delay == delay
    with pytest.raises(UsageError, match="sensor_delay"):
        validate(SimConfig(sensor_delay=SENSOR_DELAY_MAX + 1))

