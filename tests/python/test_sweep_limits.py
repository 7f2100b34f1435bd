"""safetwist.sweep's limits: --jobs and --runs out of range are a ConfigError (a ValueError)
before any run, not a dead interpreter."""

import os
import pathlib
import subprocess
import sys

import pytest

import safetwist

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "scenarios" / "paper.yaml")


def test_jobs_and_runs_out_of_range_raise_config_error():
    s = safetwist.load_scenario(PAPER, ["duration=0.5"])
    for jobs in (40000, 0, -1):
        with pytest.raises(safetwist.ConfigError, match=r"--jobs: expected a whole number from 1 to \d+"):
            safetwist.sweep(s, 2, jobs=jobs)
    with pytest.raises(ValueError, match=r"--runs: expected a whole number from 1 to 1000000"):
        safetwist.sweep(s, 10**7)
    # The limit is 4 x the hardware threads, and is itself allowed.
    limit = 4 * max(os.cpu_count() or 1, 1)
    try:
        result = safetwist.sweep(s, 2, jobs=limit)
    except safetwist.ConfigError as e:  # os.cpu_count() may count more than the C++ runtime
        assert "--jobs" in str(e)
    else:
        assert result["runs_csv"].count("\n") == 3


def test_sweep_with_40000_jobs_and_runs_does_not_end_the_interpreter():
    # Today std::terminate ends the process once threads cannot be made; afterwards the call
    # raises before any thread is started. In a child, so that a crash fails only this test.
    code = (
        "import safetwist\n"
        f"s = safetwist.load_scenario({PAPER!r}, ['duration=0.01'])\n"
        "try:\n"
        "    safetwist.sweep(s, 40000, jobs=40000)\n"
        "except safetwist.ConfigError as e:\n"
        "    print('ConfigError:', e)\n"
    )
    child = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           timeout=120, env=dict(os.environ))
    assert child.returncode == 0, child.stderr
    assert "ConfigError: --jobs: expected a whole number from 1 to" in child.stdout
