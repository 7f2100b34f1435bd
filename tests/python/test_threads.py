"""safetwist.run, compare and sweep from several Python threads at once, and the GIL they
release (README "Python": they release the GIL while C++ simulates), run by ctest as
python.threads. `make tsan` runs this file under ThreadSanitizer too (Makefile).

The GIL test: a thread keeps incrementing a Python counter, and notes the time every few
thousand increments, while the main thread is inside run() (compare(), sweep()). A GIL
held by C++ while it simulates would stop the counter for that whole stretch; released,
the counter never stops for long. The runs take 10-20 RK4 substeps per tick, so that the
simulation is most of the call (turning run()'s log into numpy arrays needs the GIL).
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
# Under ThreadSanitizer (make tsan) the C++ code is 5-15x slower: shorter runs.
SLOW = os.environ.get("SAFETWIST_TSAN") == "1"
DURATION = "duration=5" if SLOW else "duration=30"
SWEEP_DURATION, SWEEP_RUNS = ("duration=1", 3) if SLOW else ("duration=5", 8)


class Counter:
    """A thread that increments a Python integer as fast as it can get the GIL and notes
    the time every 1000 increments."""

    def __init__(self):
        self.stamps = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._count, daemon=True)

    def _count(self):
        value, clock, stamps = 0, time.perf_counter, self.stamps
        while not self._stop.is_set():
            value += 1
            if value % 1000 == 0:
                stamps.append(clock())

    def __enter__(self):
        self._thread.start()
        while not self.stamps:  # running
            time.sleep(0.001)
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def longest_stop(self, action):
        """(the longest time [s] the counter did not move during action(), its wall time)."""
        start = time.perf_counter()
        action()
        end = time.perf_counter()
        inside = [start] + [t for t in list(self.stamps) if start <= t <= end] + [end]
        return max(b - a for a, b in zip(inside, inside[1:])), end - start


def calls():
    paper = safetwist.load_scenario(PAPER, [DURATION, "integrator.substeps=20"])
    mismatch = safetwist.load_scenario(MISMATCH, [SWEEP_DURATION, "integrator.substeps=10"])
    return {
        "run": lambda: safetwist.run(paper),
        "compare": lambda: safetwist.compare(PAPER, ["pd+reference_shaping"],
                                             [DURATION, "integrator.substeps=20"]),
        "sweep": lambda: safetwist.sweep(mismatch, SWEEP_RUNS, seed=1, jobs=1),
    }


@pytest.mark.parametrize("name", ["run", "compare", "sweep"])
def test_the_call_releases_the_gil(name):
    call = calls()[name]
    call()  # warm-up (first-touch allocations, imports)
    with Counter() as counter:
        stopped, seconds = counter.longest_stop(call)
    print(f"{name}: {seconds:.3f} s, the counter stopped for at most {stopped:.3f} s")
    assert seconds > 0.1, f"{name} took only {seconds} s: too short to tell"
    # Held GIL: one stop as long as the simulation (most of the call). Released: stops of
    # the order of the interpreter's switch interval (5 ms) and the machine's scheduling.
    assert stopped < 0.5 * seconds, (name, stopped, seconds)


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
