"""safetwist.run, compare and sweep from several Python threads at once, and the GIL they
release (README "Python": they release the GIL while C++ runs), run by ctest as
python.threads. `make tsan` runs this file under ThreadSanitizer too (Makefile).

The GIL test: a thread keeps incrementing a Python counter while the main thread is inside
run() (compare(), sweep()). Holding the GIL in C++ would stop the counter for the whole
call; released, it advances at a fair share of the rate it reaches while the main thread
sleeps (which also releases the GIL).
"""
import os
import pathlib
import threading
import time

import pytest

import safetwist

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "scenarios" / "paper.yaml")
MISMATCH = str(ROOT / "scenarios" / "robust-mismatch.yaml")
# Under ThreadSanitizer (make tsan) everything is 5-15x slower: shorter runs.
SLOW = os.environ.get("SAFETWIST_TSAN") == "1"
DURATION = "duration=5" if SLOW else "duration=30"
SWEEP_DURATION, SWEEP_RUNS = ("duration=1", 3) if SLOW else ("duration=5", 8)


class Counter:
    """A thread that increments a Python integer as fast as it can get the GIL."""

    def __init__(self):
        self.value = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._count, daemon=True)

    def _count(self):
        while not self._stop.is_set():
            self.value += 1

    def __enter__(self):
        self._thread.start()
        while self.value == 0:  # running
            time.sleep(0.001)
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def during(self, action):
        """(counter increments per second during action(), its wall time [s])."""
        before, start = self.value, time.perf_counter()
        action()
        seconds = time.perf_counter() - start
        return (self.value - before) / seconds, seconds


def calls():
    paper = safetwist.load_scenario(PAPER, [DURATION])
    mismatch = safetwist.load_scenario(MISMATCH, [SWEEP_DURATION])
    return {
        "run": lambda: safetwist.run(paper),
        "compare": lambda: safetwist.compare(PAPER, ["pd+reference_shaping"], [DURATION]),
        "sweep": lambda: safetwist.sweep(mismatch, SWEEP_RUNS, seed=1, jobs=1),
    }


@pytest.mark.parametrize("name", ["run", "compare", "sweep"])
def test_the_call_releases_the_gil(name):
    call = calls()[name]
    call()  # warm-up (first-touch allocations, imports)
    with Counter() as counter:
        sleeping, _ = counter.during(lambda: time.sleep(0.2))
        running, seconds = counter.during(call)
    assert seconds > 0.05, f"{name} took only {seconds} s: too short to tell"
    # Held GIL: ~0 (only the Python around the C++ call counts). Released: the counter shares
    # the machine with the run; a tenth of its free rate is a wide margin.
    print(f"{name}: {seconds:.3f} s, counter {running:.3g}/s (sleeping: {sleeping:.3g}/s)")
    assert running > 0.1 * sleeping, (name, running, sleeping, seconds)


def test_runs_compares_and_sweeps_from_several_threads_give_the_sequential_results():
    jobs = calls()
    sequential = {
        "run": jobs["run"]()["summary_json"],
        "compare": jobs["compare"]()["comparison_csv"],
        "sweep": jobs["sweep"]()["runs_csv"],
    }
    results, errors = {}, []

    def work(key, name):
        try:
            result = jobs[name]()
            results[key] = result["summary_json"] if name == "run" else (
                result["comparison_csv"] if name == "compare" else result["runs_csv"])
        except Exception as error:  # noqa: BLE001 (reported below)
            errors.append((key, repr(error)))

    threads = [threading.Thread(target=work, args=((name, i), name))
               for i in range(2) for name in ("run", "compare", "sweep")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    for (name, _), text in results.items():
        assert text == sequential[name], name
    assert len(results) == 6


def test_one_scenario_object_shared_by_threads():
    scenario = safetwist.load_scenario(PAPER, ["duration=1"])
    expected = safetwist.run(scenario)["summary_json"]
    out = [None] * 4
    threads = [threading.Thread(target=lambda i=i: out.__setitem__(
        i, safetwist.run(scenario)["summary_json"])) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == [expected] * 4
