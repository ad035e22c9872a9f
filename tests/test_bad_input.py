"""Bad input to any command: one line on stderr, exit status 2, no traceback, nothing written.

Each row of `CASES` is (id, argv, pattern). In argv, {in} is a directory of prepared inputs
(`make_inputs`) and {out} an empty directory that receives every output; the test compares the
listing of both before and after the command, so a half-written file, a leftover temporary or a
created directory fails the row as surely as a wrong exit status. Rows run in-process through
`sandbox.cli.main` (a traceback would be an exception here).
"""

import json
import pathlib
import re

import numpy as np
import pytest

from sandbox import cli
from sandbox.genome import load_genome, save_genome
from sandbox.sim.config import SimConfig
from sandbox.viewer.synthetic import scripted_trot

CHAMPION = pathlib.Path(__file__).resolve().parents[1] / "assets" / "champion.npz"
UNWRITABLE = "/proc/1/sandbox-out"  # a directory nobody, root included, may create files in
HUGE = ["--steps", "1000000", "--substeps", "1000"]  # a tape of a billion substeps: terabytes

# genome files that load_genome must refuse: name -> (array changes, message pattern)
BAD_GENOMES = {
    "nan": ("w_ih[3, 6] = nan", r"w_ih\[3, 6\] is nan"),
    "inf": ("w_ho[15, 2] = -inf", r"w_ho\[15, 2\] is -inf"),
    "overflow": ("w_ih = w_ih.astype(float64); w_ih[0, 6] = 1e39", r"w_ih\[0, 6\] is 1e\+39, beyond float32"),
    "rho_half": ("rho = rho.astype(float64); rho[2] = 0.5", r"rho\[2\] is 0.5, not 0 or 1"),
    "rho_257": ("rho = rho.astype(int64); rho[2] = 257", r"rho\[2\] is 257, not 0 or 1"),
    "rho_nan": ("rho = rho.astype(float64); rho[2] = nan", r"rho\[2\] is nan, not 0 or 1"),
    "strings": ("w_ih = w_ih.astype(str)", r"w_ih holds <U\d+ values, not real numbers"),
    "complex": ("w_ho = w_ho + 1j", r"w_ho holds complex\d+ values, not real numbers"),
    "hidden_16": ("w_ih = zeros((13, 16)); w_ho = zeros((17, 8)); rho = zeros(16)", r"has 16 hidden units; at most 15"),
}


def _bad_genome(path, change):
    champion = load_genome(CHAMPION)
    arrays = {"w_ih": champion.w_ih[0].copy(), "w_ho": champion.w_ho[0].copy(), "rho": champion.rho[0].copy()}
    exec(change, {"nan": np.nan, "inf": np.inf, "float64": np.float64, "int64": np.int64, "str": str,
                  "zeros": np.zeros}, arrays)
    np.savez(path, **{name: arrays[name] for name in ("w_ih", "w_ho", "rho")})


def _bad_trajectory(path, **changes):
    arrays = {name: getattr(scripted_trot(steps=10), name) for name in ("t", "torso_pos", "body_pos", "body_quat",
                                                                        "joint_angle", "touch")}
    arrays.update(changes)
    np.savez(path, **{name: value for name, value in arrays.items() if value is not None})


def make_inputs(d: pathlib.Path) -> None:
    for name, (change, _) in BAD_GENOMES.items():
        _bad_genome(d / f"{name}.npz", change)
    champion = load_genome(CHAMPION)
    np.savez(d / "no_rho.npz", w_ih=champion.w_ih[0], w_ho=champion.w_ho[0])
    (d / "a_file").write_text("not a directory\n")
    (d / "not_npz.npz").write_text("not a zip file\n")
    trot = scripted_trot(steps=10)
    _bad_trajectory(d / "traj_shape.npz", body_pos=trot.body_pos[:, :8])
    _bad_trajectory(d / "traj_missing.npz", touch=None)
    _bad_trajectory(d / "traj_nan.npz", torso_pos=np.where(np.arange(3) == 1, np.nan, trot.torso_pos))
    _bad_trajectory(d / "traj_short.npz", **{name: getattr(trot, name)[:1] for name in
                                             ("t", "torso_pos", "body_pos", "body_quat", "joint_angle", "touch")})
    _bad_trajectory(d / "traj_time.npz", t=trot.t[::-1].copy())
    _bad_trajectory(d / "traj_quat.npz", body_quat=2 * trot.body_quat)
    _bad_trajectory(d / "traj_strings.npz", touch=trot.touch.astype(str))
    (d / "run").mkdir()
    (d / "run" / "run.json").write_text(json.dumps({"front": [{"hidden_units": 2}]}))  # no genome path
    (d / "run.npz").mkdir()  # outputs that are directories
    (d / "page.html").mkdir()
    (d / "seeds_huge.toml").write_text("seeds = 1000000000\n[grid]\nsteps = [500]\n")
    (d / "population_huge.toml").write_text("seeds = 2\n[grid]\npopulation = [100000000]\n")
    save_genome(d / "box_world.npz", champion, sim=SimConfig(friction_model="box"))  # beyond the MuJoCo path
    save_genome(d / "no_world.npz", champion)  # no saved world: a world option overrides nothing, says nothing
    (d / "full").mkdir()
    (d / "full" / "keep.txt").write_text("someone's result\n")


GENOME_COMMANDS = {
    "rollout": ["rollout", "--genome", "{g}"],
    "view": ["view", "{g}", "--html", "{out}/page.html"],
    "grad": ["grad", "--genome", "{g}"],
    "finetune": ["finetune", "--genome", "{g}", "--out", "{out}/tuned.npz"],
    "robustness": ["robustness", "{g}", "--out", "{out}/study"],
    "transfer": ["transfer", "{g}", "--out", "{out}/transfer"],
}
# world options that overflow float32, vanish in it or make an absurd world: (option values, message)
BAD_WORLDS = {
    "friction-overflow": (["--friction", "1e308"], r"--friction must be in \[0, 10000\], got 1e\+308"),
    "gravity-overflow": (["--gravity", "1e308"], r"--gravity must be in \[0, 1000\]"),
    "gravity-absurd": (["--gravity", "1001"], r"--gravity must be in \[0, 1000\], got 1001"),
    "drop-height-overflow": (["--drop-height", "1e308"], r"--drop-height must be in \[0, 100\]"),
    "drop-height-underflow": (["--drop-height", "1e-40"], r"--drop-height 1e-40 does not fit float32"),
    "contact-smoothing-overflow": (["--contact-smoothing", "1e308"], r"--contact-smoothing must be in \[0, 0.1\]"),
    "mass-underflow": (["--mass-scale", "torso=1e-320"], r"--mass-scale gives torso a mass factor of [\d.]+e-321; it must be in \[0.1, 1000\]"),
    "mass-overflow": (["--mass-scale", "torso=1e308"], r"--mass-scale gives torso a mass factor of 1e\+308"),
    "mass-product": (["--mass-scale", "legs=0.5", "--mass-scale", "FL=0.1"], r"gives FL_upper a mass factor of 0.05"),
    "reference-load-absurd": (["--friction-model", "box", "--friction-reference-load", "1e6"],
                              r"--friction-reference-load must be in \[0, 10000\]"),
}
WORLD_COMMANDS = {
    "rollout": ["rollout"],
    "view": ["view", str(CHAMPION), "--html", "{out}/p.html"],
    "grad": ["grad", "--genome", str(CHAMPION)],
    "finetune": ["finetune", "--genome", str(CHAMPION), "--out", "{out}/t.npz"],
    "robustness": ["robustness", str(CHAMPION), "--out", "{out}/s"],
    "bench": ["bench"],
    "evolve": ["evolve", "--out", "{out}/r"],
}
MEMORY = r"would need about [\d.e+]+ GiB of memory; [\d.]+ GiB are available"
CASES = [
    (f"{command}-{name}", argv + options, pattern)
    for command, argv in WORLD_COMMANDS.items() for name, (options, pattern) in BAD_WORLDS.items()
] + [
    ("evolve-out-current-directory", ["evolve", "--out", "."], r"output '\.' is the current directory"),
    ("robustness-group-matches-a-log", ["robustness", "--group", "g={in}/a_fil*", "--out", "{out}/s"],
     r"a_file is neither a genome file \(\.npz\) nor a run directory; narrow the pattern"),
    ("evolve-transfer-min-over-worlds", ["evolve", "--worlds", "random:2", "--objective", "transfer-min", "--out",
                                         "{out}/e"], r"transfer_min re-simulates one world in MuJoCo"),
    ("evolve-out-empty-text", ["evolve", "--out", ""], r"output '' is the current directory"),
    ("evolve-out-parent-of-current", ["evolve", "--out", ".."], r"is the current directory or holds it"),
    ("robustness-out-current-directory", ["robustness", str(CHAMPION), "--out", "."], r"is the current directory"),
    ("evolve-population-huge", ["evolve", "--population", "10000000", "--out", "{out}/r"],
     r"a population of 10000000 " + MEMORY),
    ("compare-population-huge", ["compare", "--population", "100000000", "--out", "{out}/c"],
     r"pde's population of 100000000 " + MEMORY),
    ("compare-seeds-huge", ["compare", "--seeds", "1000000000", "--out", "{out}/c"],
     r"a comparison of 3000000000 cells " + MEMORY),
    ("compare-budget-one", ["compare", "--budget", "1", "--out", "{out}/c"], r"cannot pay for the first generation"),
    ("compare-budget-below-hybrid", ["compare", "--methods", "pde,lamarckian", "--budget", "15000", "--out", "{out}/c"],
     r"a budget of 15000 creature-steps cannot pay for the first generation \(35170"),
    ("sweep-seeds-huge", ["sweep", "--grid", "{in}/seeds_huge.toml", "--out", "{out}/s"],
     r"a grid of 1000000000 seeds " + MEMORY),
    ("sweep-population-huge", ["sweep", "--grid", "{in}/population_huge.toml", "--workers", "2", "--out", "{out}/s"],
     r"2 runs at once of population 100000000 " + MEMORY),
    ("paper-seeds-huge", ["paper", "--seeds", "1000000000", "--out", "{out}/p"], r"a grid of 1000000000 seeds " + MEMORY),
    ("bench-population-huge", ["bench", "--population", "100000000"], r"a population of 100000000 " + MEMORY),
    ("bench-grad-tape-huge", ["bench", "--grad", *HUGE], r"the tape of 1000000 steps " + MEMORY),
    ("evolve-unknown-option", ["evolve", "--method", "nsga2", "--out", "{out}/r", "--foo"],
     r"^sandbox: error: unrecognized arguments: --foo$"),
    ("evolve-missing-out", ["evolve", "--method", "nsga2"],
     r"^sandbox: error: evolve: the following arguments are required: --out$"),
] + [
    (f"{command}-{name}", [a.replace("{g}", f"{{in}}/{name}.npz") for a in argv], pattern)
    for command, argv in GENOME_COMMANDS.items() for name, (_, pattern) in BAD_GENOMES.items()
] + [
    ("rollout-genome-without-rho", ["rollout", "--genome", "{in}/no_rho.npz"], r"no_rho\.npz lacks array rho$"),
    ("rollout-genome-missing", ["rollout", "--genome", "{in}/absent.npz"], r"genome file not found"),
    ("rollout-genome-not-npz", ["rollout", "--genome", "{in}/not_npz.npz"], r"cannot read genome file"),
    ("rollout-out-parent-is-a-file", ["rollout", "--out", "{in}/a_file/traj.npz"], r"a_file is not a directory"),
    ("rollout-out-unwritable", ["rollout", "--out", f"{UNWRITABLE}/traj.npz"], r"is not writable"),
    ("rollout-out-is-a-directory", ["rollout", "--out", "{out}/"], r"--out must name a \.npz file"),
    ("rollout-out-directory-named-npz", ["rollout", "--out", "{in}/run.npz"], r"run\.npz is a directory"),
    ("rollout-out-not-npz", ["rollout", "--out", "{out}/traj.txt"], r"\.npz"),
    ("rollout-steps-zero", ["rollout", "--steps", "0", "--out", "{out}/t.npz"], r"steps must be an integer"),
    ("rollout-steps-huge", ["rollout", "--steps", "2000000"], r"steps must be an integer in \[1, 1000000\]"),
    ("rollout-sensor-delay-negative", ["rollout", "--sensor-delay", "-1"], r"--sensor-delay must be an integer in"),
    ("rollout-clock-frequency-nan", ["rollout", "--clock-frequency", "nan"], r"--clock-frequency must be a finite number, got nan"),
    ("rollout-clock-without-its-weights", ["rollout", "--genome", "{in}/no_world.npz", "--clock-frequency", "1"],
     r"needs genomes with clock weights"),
    ("transfer-missing", ["transfer", "{in}/absent.npz"], r"no such run directory or genome file"),
    ("transfer-not-a-run", ["transfer", "{in}/full"], r"neither a genome file nor a run directory"),
    ("transfer-run-without-genome-path", ["transfer", "{in}/run", "--out", "{out}/t"], r"not a run directory with a readable"),
    ("transfer-steps-zero", ["transfer", str(CHAMPION), "--steps", "0", "--out", "{out}/t"], r"steps must be an integer"),
    ("transfer-out-not-empty", ["transfer", str(CHAMPION), "--out", "{in}/full"], r"already exists and is not an empty"),
    ("transfer-world-box-friction", ["transfer", "{in}/box_world.npz", "--out", "{out}/t"],
     r"MuJoCo engine cannot reproduce the world setting friction_model='box'"),
    ("transfer-threads-zero", ["transfer", str(CHAMPION), "--threads", "0", "--out", "{out}/t"], r"--threads"),
    ("view-html-is-a-directory", ["view", str(CHAMPION), "--html", "{in}/page.html"], r"page\.html is a directory"),
    ("view-html-parent-is-a-file", ["view", str(CHAMPION), "--html", "{in}/a_file/p.html"], r"is not a directory"),
    ("view-html-unwritable", ["view", str(CHAMPION), "--html", f"{UNWRITABLE}/p.html"], r"is not writable"),
    ("view-html-not-html", ["view", str(CHAMPION), "--html", "{out}/p.txt"], r"--html must name a \.html file"),
    ("view-steps-zero", ["view", str(CHAMPION), "--steps", "0", "--html", "{out}/p.html"], r"steps must be"),
    ("view-traj-shape", ["view", "{in}/traj_shape.npz", "--html", "{out}/p.html"], r"body_pos has shape \(11, 8, 3\)"),
    ("view-traj-missing", ["view", "{in}/traj_missing.npz", "--html", "{out}/p.html"], r"lacks array touch$"),
    ("view-traj-nan", ["view", "{in}/traj_nan.npz", "--html", "{out}/p.html"], r"torso_pos holds non-finite"),
    ("view-traj-short", ["view", "{in}/traj_short.npz", "--html", "{out}/p.html"], r"1 samples; a replay needs"),
    ("view-traj-time", ["view", "{in}/traj_time.npz", "--html", "{out}/p.html"], r"t must increase"),
    ("view-traj-quat", ["view", "{in}/traj_quat.npz", "--html", "{out}/p.html"], r"not of unit length"),
    ("view-traj-strings", ["view", "{in}/traj_strings.npz", "--html", "{out}/p.html"], r"touch holds <U"),
    ("view-not-npz", ["view", "{in}/not_npz.npz", "--html", "{out}/p.html"], r"cannot read genome file"),
    ("view-run-front-without-genome", ["view", "{in}/run", "--html", "{out}/p.html"], r"not a run directory"),
    ("grad-eps-inf", ["grad", "--genome", str(CHAMPION), "--check", "2", "--eps", "inf"], r"--eps must be in"),
    ("grad-eps-nan", ["grad", "--genome", str(CHAMPION), "--check", "2", "--eps", "nan"], r"--eps must be in"),
    ("grad-eps-zero", ["grad", "--genome", str(CHAMPION), "--eps", "0"], r"--eps must be in"),
    ("grad-eps-tiny", ["grad", "--genome", str(CHAMPION), "--eps", "1e-12"], r"--eps must be in"),
    ("grad-check-negative", ["grad", "--genome", str(CHAMPION), "--check", "-1"], r"--check must be >= 0"),
    ("grad-tape-too-big", ["grad", "--genome", "{in}/no_world.npz", *HUGE], r"the tape of 1000000 steps would need about "
                                                                       r"[\d.e+]+ GiB of memory; [\d.]+ GiB are available"),
    ("finetune-out-is-a-directory", ["finetune", "--genome", str(CHAMPION), "--out", "{in}/run.npz"], r"is a directory"),
    ("finetune-out-parent-is-a-file", ["finetune", "--genome", str(CHAMPION), "--out", "{in}/a_file/t.npz"],
     r"is not a directory"),
    ("finetune-out-unwritable", ["finetune", "--genome", str(CHAMPION), "--out", f"{UNWRITABLE}/t.npz"],
     r"is not writable"),
    ("finetune-tape-too-big", ["finetune", "--genome", "{in}/no_world.npz", "--out", "{out}/t.npz", "--horizon", "0", *HUGE],
     r"GiB of memory"),
    ("finetune-lr-negative", ["finetune", "--genome", str(CHAMPION), "--out", "{out}/t.npz", "--lr", "-1"], r"lr must"),
    ("robustness-out-not-empty", ["robustness", str(CHAMPION), "--out", "{in}/full"], r"not an empty directory"),
    ("robustness-out-is-a-file", ["robustness", str(CHAMPION), "--out", "{in}/a_file"], r"is not a directory"),
    ("robustness-out-unwritable", ["robustness", str(CHAMPION), "--out", f"{UNWRITABLE}/study"], r"is not writable"),
    ("robustness-threads-zero", ["robustness", str(CHAMPION), "--threads", "0"], r"argument --threads: must be a positive integer, not '0'"),
    ("robustness-steps-zero", ["robustness", str(CHAMPION), "--steps", "0", "--out", "{out}/s"], r"steps must be"),
    ("bench-population-zero", ["bench", "--population", "0"], r"--population must be at least 1"),
    ("bench-steps-zero", ["bench", "--steps", "0"], r"--steps must be at least 1"),
    ("bench-threads-zero", ["bench", "--threads", "0"], r"argument --threads: must be a positive integer, not '0'"),
    ("bench-repeats-zero", ["bench", "--repeats", "0"], r"--repeats must be at least 1"),
    ("bench-gravity-unknown", ["bench", "--gravity", "pluto"], r"gravity"),
    ("evolve-out-not-empty", ["evolve", "--out", "{in}/full"], r"not an empty directory"),
    ("evolve-out-is-a-file", ["evolve", "--out", "{in}/a_file"], r"exists and is not a directory"),
    ("evolve-out-parent-is-a-file", ["evolve", "--out", "{in}/a_file/run"], r"a_file is not a directory"),
    ("evolve-out-unwritable", ["evolve", "--out", f"{UNWRITABLE}/run"], r"is not writable"),
    ("evolve-population-two", ["evolve", "--population", "2", "--out", "{out}/r"], r"population must be >= 3"),
    ("evolve-init-scale-zero", ["evolve", "--init-scale", "0", "--out", "{out}/r"], r"init_scale must be a positive"),
    ("evolve-clock-without-weights", ["evolve", "--clock-frequency", "1", "--out", "{out}/r"],
     r"clock_frequency > 0 needs clock_inputs on"),
    ("evolve-nsga2-direct", ["evolve", "--method", "nsga2", "--connectivity", "direct", "--out", "{out}/r"],
     r"nsga2 takes connectivity layered only"),
    ("evolve-crossover-high", ["evolve", "--crossover", "1.5", "--out", "{out}/r"], r"crossover must be in \[0, 1\]"),
    ("evolve-mutation-nan", ["evolve", "--mutation", "nan", "--out", "{out}/r"], r"mutation must be a number, not nan"),
    ("evolve-hidden-max", ["evolve", "--hidden-max", "16", "--out", "{out}/r"], r"hidden_max must be in"),
    ("evolve-steps-zero", ["evolve", "--steps", "0", "--out", "{out}/r"], r"steps must be >= 1"),
    ("evolve-threads-zero", ["evolve", "--threads", "0", "--out", "{out}/r"], r"argument --threads: must be a positive integer, not '0'"),
    ("evolve-generations-text", ["evolve", "--generations", "x", "--out", "{out}/r"], r"invalid int value"),
    ("evolve-gravity-unknown", ["evolve", "--gravity", "pluto", "--out", "{out}/r"], r"gravity"),
    ("compare-every-zero", ["compare", "--every", "0", "--out", "{out}/c"], r"every must be >= 1"),
    ("compare-tune-count-zero", ["compare", "--tune-count", "0", "--out", "{out}/c"], r"tune_count and every"),
    ("compare-budget-nan", ["compare", "--budget", "nan", "--out", "{out}/c"], r"budget must be a positive finite"),
    ("compare-budget-inf", ["compare", "--budget", "inf", "--out", "{out}/c"], r"budget must be a positive finite"),
    ("compare-grad-cost-inf", ["compare", "--grad-cost", "inf", "--out", "{out}/c"], r"grad_cost must be a positive"),
    ("compare-steps-absurd", ["compare", "--steps", "100000000", "--out", "{out}/c"], r"steps must be in"),
    ("compare-method-unknown", ["compare", "--methods", "pde,magic", "--out", "{out}/c"], r"unknown method 'magic'"),
    ("compare-out-foreign", ["compare", "--grad-cost", "4", "--out", "{in}/full"], r"not a comparison directory"),
    ("compare-out-is-a-file", ["compare", "--grad-cost", "4", "--out", "{in}/a_file"], r"is not a directory"),
    ("compare-threads-text", ["compare", "--threads", "two", "--out", "{out}/c"],
     r"argument --threads: must be a positive integer, not 'two'"),
    ("sweep-threads-per-run-zero", ["sweep", "--grid", "paper", "--threads-per-run", "0", "--out", "{out}/s"],
     r"argument --threads-per-run: must be a positive integer, not '0'"),
    ("paper-threads-negative", ["paper", "--quick", "--threads", "-1", "--out", "{out}/p"],
     r"argument --threads: must be a positive integer, not '-1'"),
    ("compare-out-unwritable", ["compare", "--grad-cost", "4", "--out", f"{UNWRITABLE}/c"], r"is not writable"),
    ("compare-grad-cost-text", ["compare", "--grad-cost", "fast", "--out", "{out}/c"], r"a number or .measure."),
    ("compare-option-of-no-method", ["compare", "--methods", "pde", "--lr", "0.1", "--out", "{out}/c"],
     r"--lr is a setting of none of the methods compared"),
    ("evolve-option-of-another-method", ["evolve", "--tune-count", "2", "--out", "{out}/r"],
     r"pde has no setting .tune_count."),
    ("readings-unknown", ["readings", "--tiny", "--readings", "original,walking", "--out", "{out}/r"],
     r"unknown reading 'walking'; choose from original, "),
    ("readings-confirm-unnamed", ["readings", "--tiny", "--confirm", "--out", "{out}/r"],
     r"--confirm needs --readings"),
    ("readings-seeds-beyond-the-choice", ["readings", "--tiny", "--seeds", "11", "--out", "{out}/r"],
     r"--seeds must be in \[1, 10\]"),
    ("readings-out-foreign", ["readings", "--tiny", "--readings", "limit_bounce", "--out", "{in}/full"], r"not a readings study directory"),
]


def _listing(*roots: pathlib.Path) -> list:
    return sorted((str(p), p.stat().st_size if p.is_file() else -1) for root in roots for p in root.rglob("*"))


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("inputs")
    make_inputs(d)
    return d


@pytest.mark.parametrize("argv, pattern", [case[1:] for case in CASES], ids=[case[0] for case in CASES])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(argv, pattern, inputs, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    monkeypatch.chdir(out)  # whatever a command might write by a relative name lands in the listing too
    argv = [a.replace("{in}", str(inputs)).replace("{out}", str(out)) for a in argv]
    before = _listing(inputs, out)
    status = cli.main(argv)
    captured = capsys.readouterr()
    lines = [line for line in captured.err.splitlines() if line.strip() and not line.startswith("Warp ")]
    assert status == 2, captured.err
    assert len(lines) == 1 and lines[0].startswith("sandbox: error: "), captured.err
    assert re.search(pattern, lines[0]), lines[0]
    assert "Traceback" not in captured.err and captured.out == ""
    assert _listing(inputs, out) == before


def test_every_threads_option_has_one_help_text_and_one_check():
    """`--threads` is `sandbox.options.add_threads_argument` in every command that simulates."""
    parsers = {name: cli.build_parser(name)._subparsers._group_actions[0].choices[name]
               for name in ("bench", "compare", "evolve", "paper", "robustness", "sensitivity", "sweep")}
    benchmarks = cli.build_parser("benchmark")._subparsers._group_actions[0].choices["benchmark"]
    for name, parser in benchmarks._subparsers._group_actions[0].choices.items():
        parsers[f"benchmark {name}"] = parser
    for name, parser in parsers.items():
        action = next(a for a in parser._actions if a.dest in ("threads", "threads_per_run"))
        assert action.help.startswith("simulator CPU threads") and action.help.endswith(f"(default {action.default})")
        assert action.type.__name__ == "positive_int" and action.metavar == "K", name
    assert cli.main(["sensitivity", "--out", "unused", "--threads", "0"]) == 2
