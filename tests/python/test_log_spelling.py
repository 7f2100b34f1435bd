"""safetwist.plot reads a log.csv of today's spelling (q_dot1, qr_dot1) and of the older one
(dq1, dqr1) with the same column names, so that figures of old runs can still be drawn."""
import numpy as np

from safetwist.run_figures import load_log


def _write(path, header):
    path.write_text(",".join(header) + "\n0,1,2,3,4\n0.001,5,6,7,8\n")


def test_old_and_new_spellings_read_the_same(tmp_path):
    _write(tmp_path / "new.csv", ["t", "q1", "q_dot1", "qr1", "qr_dot1"])
    _write(tmp_path / "old.csv", ["t", "q1", "dq1", "qr1", "dqr1"])
    new, old = load_log(tmp_path / "new.csv"), load_log(tmp_path / "old.csv")
    assert sorted(old) == sorted(new) == ["q1", "q_dot1", "qr1", "qr_dot1", "t"]
    for name in new:
        np.testing.assert_array_equal(old[name], new[name])
    np.testing.assert_array_equal(new["qr_dot1"], [4.0, 8.0])


def test_names_that_merely_start_alike_are_kept(tmp_path):
    _write(tmp_path / "other.csv", ["t", "dq", "dqx1", "dq1x", "q1"])
    assert sorted(load_log(tmp_path / "other.csv")) == ["dq", "dq1x", "dqx1", "q1", "t"]
