"""The Python package: its one version and its pins; run by ctest as python.pytest, and by
`make pip-check` against the package installed with `pip install .` into a fresh environment.

- safetwist.__version__, `safetwist --version` and project(VERSION) of CMakeLists.txt say the
  same version (and, installed, the package's metadata).
- pyproject.toml pins every requirement exactly, at the versions of deps/pypi-requirements.txt
  and deps/pip-check-constraints.txt where those name the same package, and builds against
  every C++ wheel of deps/pypi-requirements.txt.
- With SAFETWIST_INSTALLED set to the environment's prefix (make pip-check): the module
  imported is the installed copy, the CLI is its console script, both load libmujoco from
  the installed mujoco-core wheel, the CLI draws its figures with that environment's Python,
  and the environment holds exactly the pinned packages.
"""
import importlib.metadata
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import tomllib

import pytest

import safetwist

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("SAFETWIST_CLI", str(ROOT / "build" / "bin" / "safetwist"))
INSTALLED = os.environ.get("SAFETWIST_INSTALLED")
installed_only = pytest.mark.skipif(not INSTALLED, reason="make pip-check runs it (installed)")


def project_version():
    """The version in project(safetwist VERSION ...) of CMakeLists.txt."""
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(safetwist\s+VERSION\s+([0-9]+(?:\.[0-9]+)*)", text)
    assert match, "CMakeLists.txt has no project(safetwist VERSION ...)"
    return match.group(1)


def normalized(name):
    return re.sub(r"[-_.]+", "-", name).lower()


def exact_pins(requirements, where):
    """{normalized name: version} of requirement strings that must all be NAME==VERSION."""
    pins = {}
    for requirement in requirements:
        match = re.fullmatch(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)\s*==\s*([^\s;,]+)\s*", requirement)
        assert match, f"{where}: {requirement!r} is not an exact pin NAME==VERSION"
        name = normalized(match.group(1))
        assert name not in pins, f"{where}: {name} twice"
        pins[name] = match.group(2)
    return pins


def requirements_file(path):
    lines = [line.split("#", 1)[0].strip() for line in path.read_text().splitlines()]
    return exact_pins([line for line in lines if line], path.name)


def pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_the_version_is_the_one_of_cmakelists():
    version = project_version()
    assert safetwist.__version__ == version
    result = subprocess.run([CLI, "--version"], capture_output=True, text=True, check=True)
    assert result.stdout == f"safetwist {version}\n"
    # pyproject.toml takes it from the same line (nothing else may state a version).
    assert pyproject()["project"]["dynamic"] == ["version"]
    assert "version" not in pyproject()["project"]


def test_every_pin_is_exact_and_the_same_everywhere():
    build = exact_pins(pyproject()["build-system"]["requires"], "[build-system] requires")
    run = exact_pins(pyproject()["project"]["dependencies"], "[project] dependencies")
    venv = requirements_file(ROOT / "deps" / "pypi-requirements.txt")
    check = requirements_file(ROOT / "deps" / "pip-check-constraints.txt")
    lists = {"build requires": build, "dependencies": run, "pypi-requirements.txt": venv,
             "pip-check-constraints.txt": check}
    for a, pins_a in lists.items():
        for b, pins_b in lists.items():
            for name in pins_a.keys() & pins_b.keys():
                assert pins_a[name] == pins_b[name], \
                    f"{name}: {pins_a[name]} in {a}, {pins_b[name]} in {b}"
    # The package builds against the C++ wheels of the project's environment (all but the
    # robot files, which only the tests read) and needs MuJoCo's and Pinocchio's at run time.
    assert set(venv) - {"example-robot-data"} <= set(build)
    assert {"mujoco-core", "numpy", "libpinocchio"} <= set(run)
    # make pip-check constrains every requirement of the package and its build.
    assert set(build) | set(run) <= set(check)
    # CMake checks the libraries it finds against the same versions.
    cmake = (ROOT / "cmake" / "SafetwistPyPI.cmake").read_text()
    for variable, name in (("SAFETWIST_MUJOCO_VERSION", "mujoco-core"),
                           ("SAFETWIST_PINOCCHIO_VERSION", "libpinocchio")):
        match = re.search(rf"set\({variable} ([^)\s]+)\)", cmake)
        assert match and match.group(1) == venv[name], f"{variable} is not {venv[name]}"


def test_the_cli_entry_point_runs_the_program_with_this_python_and_package():
    # The console script `safetwist` (safetwist._cli:main) execs the C++ program; here the
    # program is /usr/bin/env, which prints the environment the program would get.
    code = ("import pathlib, safetwist._cli as cli\n"
            "cli.binary = lambda: pathlib.Path('/usr/bin/env')\n"
            "cli.main()\n")
    environment = {k: v for k, v in os.environ.items()
                   if k not in ("SAFETWIST_PYTHON", "SAFETWIST_SCRIPTS_DIR")}
    printed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=environment, check=True).stdout.splitlines()
    package_parent = pathlib.Path(safetwist.__file__).resolve().parents[1]
    assert f"SAFETWIST_PYTHON={sys.executable}" in printed
    assert f"SAFETWIST_SCRIPTS_DIR={package_parent}" in printed
    # What the caller set is kept.
    environment["SAFETWIST_PYTHON"] = "/somewhere/python3"
    printed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=environment, check=True).stdout.splitlines()
    assert "SAFETWIST_PYTHON=/somewhere/python3" in printed


def site_packages():
    return pathlib.Path(sysconfig.get_paths()["platlib"]).resolve()


@installed_only
def test_the_tests_run_the_installed_package():
    prefix = pathlib.Path(INSTALLED).resolve()
    assert pathlib.Path(sys.prefix).resolve() == prefix
    assert site_packages().is_relative_to(prefix)
    assert pathlib.Path(safetwist.__file__).resolve().is_relative_to(site_packages())
    assert pathlib.Path(safetwist._safetwist.__file__).resolve().is_relative_to(site_packages())
    assert not any("build/python" in entry for entry in sys.path), sys.path
    assert pathlib.Path(CLI) == prefix / "bin" / "safetwist"
    assert importlib.metadata.version("safetwist") == project_version()


@installed_only
def test_the_installed_extension_and_cli_load_the_installed_libmujoco():
    mujoco = site_packages() / "mujoco" / "libmujoco.so.4.1.0"
    maps = pathlib.Path("/proc/self/maps").read_text()
    loaded = {pathlib.Path(line.split()[-1]) for line in maps.splitlines() if "libmujoco" in line}
    assert loaded == {mujoco}, loaded
    program = site_packages() / "safetwist" / "bin" / "safetwist"
    libraries = subprocess.run(["ldd", str(program)], capture_output=True, text=True,
                               check=True).stdout
    assert "not found" not in libraries, libraries
    resolved = re.search(r"libmujoco\.so\.4\.1\.0 => (\S+)", libraries)
    assert resolved and pathlib.Path(resolved.group(1)).resolve() == mujoco.resolve(), libraries


@installed_only
def test_the_installed_cli_draws_figures_with_the_installed_package(tmp_path):
    out = tmp_path / "paper"
    environment = {k: v for k, v in os.environ.items()
                   if k not in ("SAFETWIST_PYTHON", "SAFETWIST_SCRIPTS_DIR", "PYTHONPATH")}
    result = subprocess.run([CLI, "run", str(ROOT / "scenarios" / "paper.yaml"), "--out",
                             str(out), "--quiet"], capture_output=True, text=True,
                            env=environment, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "figures failed" not in result.stderr
    figures = sorted((out / "figures").glob("*.png"))
    assert figures and all(p.stat().st_size > 0 for p in figures), result.stderr
    assert (out / "summary.json").is_file()
    # The exit status of the program comes through the console script: bad input is 2.
    missing = subprocess.run([CLI, "run", str(tmp_path / "missing.yaml"), "--out",
                              str(tmp_path / "bad")], capture_output=True, text=True)
    assert missing.returncode == 2 and "missing.yaml" in missing.stderr
    assert not (tmp_path / "bad").exists()


@installed_only
def test_the_environment_holds_exactly_the_pinned_packages():
    pins = requirements_file(ROOT / "deps" / "pip-check-constraints.txt")
    seeded = {"pip", "setuptools", "safetwist"}  # python3 -m venv's, and the package itself
    found = {normalized(d.metadata["Name"]): d.version
             for d in importlib.metadata.distributions()}
    unpinned = {name: v for name, v in found.items() if name not in seeded and name not in pins}
    assert not unpinned, f"not in deps/pip-check-constraints.txt: {unpinned}"
    for name, version in found.items():
        if name in pins:
            assert version == pins[name], f"{name} {version}, pinned {pins[name]}"
