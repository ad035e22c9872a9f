"""Installing and starting: a plain wheel install works from any directory and has what its
commands import, and a command on a CPU machine says nothing about CUDA but does announce a cold
kernel compile."""

import ast
import email
import importlib.metadata
import json
import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig
import zipfile

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from sandbox.sim import startup

ROOT = pathlib.Path(__file__).resolve().parent.parent


def subprocess_env(**extra) -> dict:
    """The environment without PYTHONPATH (unless given), so a subprocess imports the sandbox it
    is meant to: the wheel's, or this checkout's."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return env | extra


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> pathlib.Path:
    """The wheel `pip` builds (isolated, as `pip install .` does) from a copy of the sources, so the
    build leaves nothing in the checkout."""
    src = tmp_path_factory.mktemp("src")
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src)
    for name in ("sandbox", "assets"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__"))
    dist = tmp_path_factory.mktemp("dist")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(dist), str(src)],
                   check=True, capture_output=True, timeout=300)
    (path,) = dist.glob("sandbox-*.whl")
    return path


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory) -> pathlib.Path:
    """A fresh venv holding only the wheel; its dependencies come from this interpreter's
    site-packages through a .pth file (installing torch and warp again would take minutes)."""
    root = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(root)], check=True, timeout=120)
    query = "import sysconfig; print(sysconfig.get_paths()['purelib'])"
    site = pathlib.Path(subprocess.check_output([root / "bin" / "python", "-c", query], text=True).strip())
    shared = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (site / "shared_dependencies.pth").write_text("\n".join(sorted(shared)) + "\n")
    subprocess.run([sys.executable, "-m", "pip", "--python", str(root / "bin" / "python"), "install", "-q",
                    "--no-deps", "--no-index", str(wheel)], check=True, capture_output=True, timeout=300)
    return root


def run_in_empty_dir(venv, tmp_path, *argv):
    cwd = tmp_path / "empty"
    cwd.mkdir(exist_ok=True)
    return subprocess.run([str(a) for a in argv], cwd=cwd, env=subprocess_env(), capture_output=True, text=True,
                          timeout=600)


@pytest.mark.wheel
def test_the_wheel_holds_every_module_and_every_asset(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    modules = {p.relative_to(ROOT).as_posix() for p in (ROOT / "sandbox").rglob("*.py")}
    assets = {"sandbox/" + p.relative_to(ROOT).as_posix() for p in (ROOT / "assets").rglob("*") if p.is_file()}
    assert modules - names == set(), "a package is missing from pyproject's [tool.setuptools] packages"
    assert assets - names == set(), "an asset is missing from pyproject's package-data"
    assert "sandbox/assets/quadruped.xml" in names


@pytest.mark.wheel
def test_a_plain_install_runs_rollout_and_evolve_from_an_empty_directory(venv, tmp_path):
    source = run_in_empty_dir(venv, tmp_path, venv / "bin" / "python", "-c",
                              "from sandbox.sim.morphology import load_morphology; print(load_morphology().source)")
    assert source.returncode == 0, source.stderr
    mjcf = pathlib.Path(source.stdout.strip())
    assert mjcf.is_relative_to(venv) and "site-packages" in mjcf.parts and not mjcf.is_relative_to(ROOT)

    rollout = run_in_empty_dir(venv, tmp_path, venv / "bin" / "sandbox", "rollout", "--steps", "20", "--json")
    assert rollout.returncode == 0, rollout.stderr
    summary = json.loads(rollout.stdout)
    assert summary["steps"] == 20 and summary["valid"] is True
    assert not [line for line in rollout.stderr.splitlines() if "CUDA" in line]

    evolve = run_in_empty_dir(venv, tmp_path, venv / "bin" / "sandbox", "evolve", "--population", "4",
                              "--generations", "2", "--steps", "20", "--out", "x")
    assert evolve.returncode == 0, evolve.stderr
    assert (tmp_path / "empty" / "x" / "run.json").is_file()


OPTIONAL_IMPORTS = {"mujoco": "mujoco"}  # import name -> the extra that installs it (pip install 'sandbox[mujoco]')


def third_party_imports() -> set[str]:
    """Top-level names of every non-standard module the package imports, lazily or not."""
    names = set()
    for path in (ROOT / "sandbox").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names.add(node.module.split(".")[0])
    return {n for n in names if n not in sys.stdlib_module_names and n != "sandbox"}


def without_extras(requirements: list[str]) -> list[str]:
    return [r for r in requirements if not Requirement(r).marker or Requirement(r).marker.evaluate({"extra": ""})]


def runtime_closure(requirements: list[str]) -> set[str]:
    """The distributions a plain install brings: the requirements without extras, transitively."""
    seen, todo = set(), without_extras(requirements)
    while todo:
        name = canonicalize_name(Requirement(todo.pop()).name)
        if name in seen:
            continue
        seen.add(name)
        try:
            todo += without_extras(importlib.metadata.requires(name) or [])
        except importlib.metadata.PackageNotFoundError:
            pass  # required but absent here: an import of it would fail in every test anyway
    return seen


@pytest.mark.wheel
def test_every_module_the_commands_import_comes_with_a_plain_install(wheel):
    with zipfile.ZipFile(wheel) as zf:
        meta = email.message_from_bytes(zf.read("sandbox-0.1.0.dist-info/METADATA"))
    installed = runtime_closure(meta.get_all("Requires-Dist"))
    provider = importlib.metadata.packages_distributions()
    missing = {name: provider.get(name) for name in third_party_imports() - set(OPTIONAL_IMPORTS)
               if not {canonicalize_name(d) for d in provider.get(name, [])} & installed}
    assert "scipy" in installed and missing == {}, f"imported but only in the dev extras or nowhere: {missing}"
    # an optional engine is its own extra (imported only by the command that needs it; tests/test_transfer.py
    # checks the one-line error without it), never only a dev dependency
    assert set(OPTIONAL_IMPORTS.values()) <= set(meta.get_all("Provides-Extra"))


def test_the_cuda_filter_drops_only_the_missing_driver_line(capfd):
    noise = b"Warp CUDA warning: Could not find or load the NVIDIA CUDA driver. GPU execution will not be available.\n"
    with startup.native_stderr_without(startup.CUDA_DRIVER_MISSING):
        os.write(2, b"a real warning\n" + noise + b"Warp CUDA error: another\n")
    err = capfd.readouterr().err
    assert err == "a real warning\nWarp CUDA error: another\n"


def test_the_kernel_cache_is_cold_when_empty_and_warm_after_a_rollout(tmp_path):
    import warp as wp

    from sandbox.sim.rollout import rollout

    module = wp.get_module("sandbox.sim.kernel")
    rollout("zero", steps=2)
    assert not startup.kernel_cache_is_cold(module)
    assert startup.kernel_cache_is_cold(module, cache_dir=tmp_path)


def test_a_cold_cache_announces_the_compile_once_and_nothing_about_cuda(tmp_path):
    """Importing the kernels decides; the compile itself (20 s to a minute) is not run here."""
    env = subprocess_env(PYTHONPATH=str(ROOT), WARP_CACHE_PATH=str(tmp_path))
    cold = subprocess.run([sys.executable, "-c", "import sandbox.sim.kernel, sandbox.sim.simulator"], cwd=ROOT,
                          env=env, capture_output=True, text=True, timeout=300)
    assert cold.returncode == 0, cold.stderr
    assert cold.stderr.count(startup.COMPILE_NOTICE) == 1
    assert len(cold.stderr.splitlines()) == 1 and "CUDA" not in cold.stderr


def test_a_command_on_a_warm_cache_prints_nothing_on_stderr():
    from sandbox.sim.rollout import rollout

    rollout("zero", steps=2)  # warms the cache in this process's cache directory
    warm = subprocess.run([sys.executable, "-m", "sandbox.cli", "rollout", "--steps", "5", "--json"], cwd=ROOT,
                          env=subprocess_env(PYTHONPATH=str(ROOT)), capture_output=True, text=True, timeout=300)
    assert warm.returncode == 0 and json.loads(warm.stdout)["steps"] == 5
    assert warm.stderr == ""


def test_the_notebooks_name_the_kernel_that_setup_registers_in_the_venv():
    names = {json.loads(p.read_text())["metadata"]["kernelspec"]["name"] for p in (ROOT / "notebooks").glob("*.ipynb")}
    assert names == {"sandbox"}
    assert "ipykernel install --sys-prefix --name sandbox" in (ROOT / "setup.sh").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("tool", ["lab", "nbconvert"])
def test_the_jupyter_tools_of_the_notebook_instructions_are_installed(tool):
    result = subprocess.run([sys.executable, "-m", "jupyter", tool, "--version"], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0 and result.stdout.strip()[0].isdigit(), result.stderr
