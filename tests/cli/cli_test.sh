#!/usr/bin/env bash
# cli_test.sh CASE SAFETWIST_BINARY SOURCE_DIR: one end-to-end case of the CLI.
source "$(dirname "$0")/common.sh" "$@"

case $case_name in
  bad_input_exit_2_nothing_written)
    short_scenario
    # missing key
    sed -e '/^duration:/d' "$work/short.yaml" >"$work/missing.yaml"
    run run "$work/missing.yaml" --out "$work/o1" --no-figures
    [ $rc -eq 2 ] || fail "missing key: exit $rc, expected 2"
    grep -q "duration" <<<"$err" || fail "missing key: message does not name 'duration': $err"
    [ ! -e "$work/o1" ] || fail "missing key: output directory was created"
    # unknown key
    sed -e 's/^control_rate:/control_rte:/' "$work/short.yaml" >"$work/unknown.yaml"
    run run "$work/unknown.yaml" --out "$work/o2" --no-figures
    [ $rc -eq 2 ] || fail "unknown key: exit $rc, expected 2"
    grep -q "control_rte" <<<"$err" || fail "unknown key: message does not name it: $err"
    grep -q "unknown.yaml:[0-9]*:[0-9]*" <<<"$err" || fail "unknown key: no file:line:col: $err"
    [ ! -e "$work/o2" ] || fail "unknown key: output directory was created"
    # wrongly sized key
    sed -e 's/amplitude: \[1.5, 0.6, 0.9\]/amplitude: [1.5, 0.6]/' "$work/short.yaml" >"$work/size.yaml"
    run run "$work/size.yaml" --out "$work/o3" --no-figures
    [ $rc -eq 2 ] || fail "wrong size: exit $rc, expected 2"
    grep -q "trajectory.amplitude" <<<"$err" || fail "wrong size: message does not name the key: $err"
    grep -q "expected 3 values" <<<"$err" || fail "wrong size: no expected count: $err"
    [ ! -e "$work/o3" ] || fail "wrong size: output directory was created"
    # missing file, bad override
    run run "$work/nope.yaml" --out "$work/o4"
    [ $rc -eq 2 ] || fail "missing file: exit $rc"
    run run "$work/short.yaml" --out "$work/o5" --set controller.alpha=-1
    [ $rc -eq 2 ] || fail "bad --set: exit $rc"
    grep -q "alpha" <<<"$err" || fail "bad --set: message: $err"
    # --out below a file: a usage error before anything runs, nothing written
    : >"$work/plain"
    run run "$work/short.yaml" --out "$work/plain/sub/out" --no-figures
    [ $rc -eq 2 ] || fail "--out below a file: exit $rc, expected 2"
    grep -q "is not a directory" <<<"$err" || fail "--out below a file: message: $err"
    rm "$work/plain"
    [ -z "$(ls -A "$work" | grep -v -E '^(short|missing|unknown|size)\.yaml$|^stdout$|^stderr$')" ] ||
      fail "stray files: $(ls -A "$work")"
    ;;
  run_writes_outputs)
    short_scenario
    run run "$work/short.yaml" --out "$work/out" --no-figures
    [ $rc -eq 0 ] || fail "exit $rc: $err"
    [ -s "$work/out/log.csv" ] || fail "no log.csv"
    [ -s "$work/out/summary.json" ] || fail "no summary.json"
    header=$(head -1 "$work/out/log.csv")
    for col in t q1 q3 q_dot1 qd2 qr2 e3 sigma1 gamma3 tau2 phi1 phi2; do
      grep -q -E "(^|,)$col(,|$)" <<<"$header" || fail "column $col missing in: $header"
    done
    rows=$(($(wc -l <"$work/out/log.csv") - 1))
    [ $rows -eq 2001 ] || fail "expected 2001 rows (2 s at 1 kHz, both ends), got $rows"
    for key in scenario max_constraint_value violation_time rms_tracking_error \
        max_tracking_error rms_tracking_error_per_joint max_tracking_error_per_joint \
        rms_torque torque_variation max_sigma_norm gamma_max gamma_min gamma_final; do
      grep -q "\"$key\":" "$work/out/summary.json" || fail "summary.json lacks $key"
    done
    grep -q "max constraint value" <<<"$out" || fail "no summary on stdout: $out"
    # An existing DIR is not overwritten without --force (exit 2, DIR unchanged).
    run run "$work/short.yaml" --out "$work/out" --no-figures --set safety.method=none
    [ $rc -eq 2 ] || fail "existing DIR without --force: exit $rc, expected 2"
    grep -q -- "--force" <<<"$err" || fail "existing DIR: message does not mention --force: $err"
    grep -q '"safety": "reference_shaping"' "$work/out/summary.json" || fail "DIR changed without --force"
    # With --force a second run replaces it; no temporary directory is left behind.
    run run "$work/short.yaml" --out "$work/out" --no-figures --set safety.method=none --force
    [ $rc -eq 0 ] || fail "second run with --force: exit $rc: $err"
    grep -q '"safety": "none"' "$work/out/summary.json" || fail "second run did not replace output"
    [ -z "$(ls -A "$work" | grep partial)" ] || fail "temporary directory left: $(ls -A "$work")"
    # A directory that is not a safetwist output is not replaced, even with --force.
    mkdir -p "$work/precious" && echo keep >"$work/precious/file.txt"
    run run "$work/short.yaml" --out "$work/precious" --no-figures --force
    [ $rc -eq 2 ] || fail "foreign directory with --force: exit $rc, expected 2"
    grep -q "not a safetwist output" <<<"$err" || fail "foreign directory: message: $err"
    [ -f "$work/precious/file.txt" ] || fail "foreign file removed"
    # Neither is a file.
    echo x >"$work/afile"
    run run "$work/short.yaml" --out "$work/afile" --no-figures --force
    [ $rc -eq 2 ] || fail "--out names a file: exit $rc, expected 2"
    grep -q "not a directory" <<<"$err" || fail "--out names a file: message: $err"
    ;;
  failed_run_keeps_partial_output)
    short_scenario
    # A good earlier output in DIR; then a run that diverges (alpha = 1e9: gamma overflows).
    run run "$work/short.yaml" --out "$work/out" --no-figures
    [ $rc -eq 0 ] || fail "first run: exit $rc: $err"
    cp "$work/out/summary.json" "$work/good.json"
    run run "$work/short.yaml" --out "$work/out" --no-figures --force --set controller.alpha=1e9
    [ $rc -eq 1 ] || fail "diverging run: exit $rc, expected 1"
    grep -q "stopped at t = " <<<"$err" || fail "diverging run: no reason on stderr: $err"
    grep -q "out.failed" <<<"$err" || fail "diverging run: message does not say where: $err"
    # DIR keeps the earlier, complete output; the partial one is in DIR.failed with the reason.
    cmp -s "$work/good.json" "$work/out/summary.json" || fail "a failed run changed DIR"
    [ -f "$work/out.failed/FAILED.txt" ] || fail "no DIR.failed/FAILED.txt"
    grep -q "reason: the simulation stopped at t = " "$work/out.failed/FAILED.txt" ||
      fail "FAILED.txt: $(cat "$work/out.failed/FAILED.txt")"
    grep -q '"status": "non_finite' "$work/out.failed/summary.json" || fail "partial summary.json status"
    rows=$(($(wc -l <"$work/out.failed/log.csv") - 1))
    [ $rows -ge 1 ] && [ $rows -lt 2001 ] || fail "partial log: $rows rows"
    [ -z "$(ls -A "$work" | grep partial)" ] || fail "temporary directory left: $(ls -A "$work")"
    # A write that fails (nothing can be created in /proc, even as root) exits 1, says why,
    # and claims no partial output, since none could be kept. (A parent that is a file is
    # refused before the run: bad_input_exit_2_nothing_written.)
    run run "$work/short.yaml" --out /proc/safetwist-cli-test/sub --no-figures
    [ $rc -eq 1 ] || fail "write into /proc: exit $rc, expected 1"
    grep -q "error" <<<"$err" || fail "write into /proc: no message"
    ! grep -q "partial output is in" <<<"$err" || fail "write into /proc: claims a partial output: $err"
    ;;
  figures)
    short_scenario
    run run "$work/short.yaml" --out "$work/out"
    [ $rc -eq 0 ] || fail "exit $rc: $err"
    for f in fig1_reference fig2_constraint fig3_gamma fig4_tracking_error; do
      [ -s "$work/out/figures/$f.png" ] || fail "figure $f.png missing"
      head -c 8 "$work/out/figures/$f.png" | od -An -c | grep -q "P   N   G" || fail "$f.png is not a PNG"
    done
    ;;
  check_command)
    run check "$src/scenarios/paper.yaml"
    [ $rc -eq 0 ] || fail "check paper.yaml: exit $rc: $err"
    grep -q "70001 ticks" <<<"$out" || fail "check output: $out"
    run check "$src/scenarios/paper-nominal.yaml"
    [ $rc -eq 0 ] || fail "check paper-nominal.yaml: exit $rc: $err"
    ;;
  cli_usage_errors)
    run
    [ $rc -eq 2 ] || fail "no subcommand: exit $rc, expected 2"
    run run "$src/scenarios/paper.yaml"
    [ $rc -eq 2 ] || fail "run without --out: exit $rc, expected 2"
    grep -q -- "--out" <<<"$err" || fail "message does not name --out: $err"
    run --help
    [ $rc -eq 0 ] || fail "--help: exit $rc"
    run --version
    [ $rc -eq 0 ] || fail "--version: exit $rc"
    ;;
  compare_writes_table_and_figures)
    short_scenario
    methods="adaptive_super_twisting+reference_shaping,pd+cbf_qp,sliding_mode+clamp,super_twisting+none"
    run compare "$work/short.yaml" --out "$work/cmp" --methods "$methods" -q
    [ $rc -eq 0 ] || fail "exit $rc: $err"
    [ -s "$work/cmp/comparison.csv" ] || fail "no comparison.csv"
    [ -s "$work/cmp/comparison.md" ] || fail "no comparison.md"
    rows=$(($(wc -l <"$work/cmp/comparison.csv") - 1))
    [ $rows -eq 4 ] || fail "expected 4 method rows, got $rows"
    header=$(head -1 "$work/cmp/comparison.csv")
    for col in method max_constraint_value violation_time rms_tracking_error max_tracking_error \
        rms_torque torque_variation torque_high_frequency_share; do
      grep -q -E "(^|,)$col(,|$)" <<<"$header" || fail "column $col missing in: $header"
    done
    for m in ${methods//,/ }; do
      grep -q "^| $m |" "$work/cmp/comparison.md" || fail "comparison.md lacks $m"
      [ -s "$work/cmp/methods/$m/summary.json" ] || fail "no summary for $m"
      [ -s "$work/cmp/methods/$m/trace.csv" ] || fail "no trace for $m"
      [ ! -e "$work/cmp/methods/$m/log.csv" ] || fail "log.csv written without --logs"
    done
    # each method's summary says what ran
    grep -q '"controller": "pd"' "$work/cmp/methods/pd+cbf_qp/summary.json" || fail "pd summary"
    grep -q '"safety": "cbf_qp"' "$work/cmp/methods/pd+cbf_qp/summary.json" || fail "cbf summary"
    for f in compare_constraint compare_torque compare_error; do
      head -c 8 "$work/cmp/figures/$f.png" 2>/dev/null | od -An -c | grep -q "P   N   G" ||
        fail "$f.png missing or not a PNG"
    done
    # --logs writes the full logs
    run compare "$work/short.yaml" --out "$work/cmp2" --methods pd+none --logs --no-figures -q
    [ $rc -eq 0 ] || fail "--logs: exit $rc: $err"
    [ -s "$work/cmp2/methods/pd+none/log.csv" ] || fail "--logs: no log.csv"
    ;;
  compare_bad_input_exit_2)
    short_scenario
    run compare "$work/short.yaml" --out "$work/c1" --methods "pd+reference_shaping,nosuch+none"
    [ $rc -eq 2 ] || fail "unknown controller: exit $rc, expected 2"
    grep -q "nosuch" <<<"$err" || fail "unknown controller: message does not name it: $err"
    run compare "$work/short.yaml" --out "$work/c2" --methods "pd+shaping"
    [ $rc -eq 2 ] || fail "unknown safety: exit $rc, expected 2"
    grep -q "reference_shaping" <<<"$err" || fail "unknown safety: no list of known names: $err"
    run compare "$work/short.yaml" --out "$work/c3" --methods "pd+none,pd+none"
    [ $rc -eq 2 ] || fail "duplicate: exit $rc, expected 2"
    run compare "$work/short.yaml" --out "$work/c4" --methods "pd+none" --set controller.c=-1
    [ $rc -eq 2 ] || fail "bad base scenario: exit $rc, expected 2"
    run compare "$work/short.yaml" --out "$work/c5" --methods "bad+none" \
      --set 'compare.controllers.bad={type: pd, kp: -1, kd: 1}'
    [ $rc -eq 2 ] || fail "bad method block: exit $rc, expected 2"
    grep -q "method 'bad+none'" <<<"$err" || fail "message does not name the method: $err"
    grep -q "kp" <<<"$err" || fail "message does not name the gain: $err"
    # MuJoCo robots: a missing file and a wrong joint count name the file, exit 2.
    run run "$src/scenarios/paper-mujoco.yaml" --out "$work/c6" --set 'robot={type: mujoco, file: nosuch.xml}'
    [ $rc -eq 2 ] || fail "missing MJCF: exit $rc, expected 2"
    grep -q "nosuch.xml" <<<"$err" || fail "missing MJCF: message does not name the file: $err"
    run run "$src/scenarios/paper-mujoco.yaml" --out "$work/c7" \
      --set "controller_model={type: mujoco, file: $src/models/panda.xml}"
    [ $rc -eq 2 ] || fail "7-joint model for a 3-joint robot: exit $rc, expected 2"
    grep -q "7 joints" <<<"$err" || fail "joint count: message: $err"
    for d in c1 c2 c3 c4 c5 c6 c7; do [ ! -e "$work/$d" ] || fail "$d written on bad input"; done
    [ -z "$(ls -A "$work" | grep partial)" ] || fail "temporary directory left: $(ls -A "$work")"
    ;;
  sweep_shards_merge_with_gnu_parallel)
    # A short uncertain scenario; the sweep, its shards run by GNU parallel, and the merge.
    short_scenario
    cat >>"$work/short.yaml" <<'YAML'
uncertainty:
  controller_model: {relative: 0.3}
  disturbance_scale: {min: 0.5, max: 3}
measurement: {position_noise: 1.0e-4}
YAML
    sed -i -e 's/^duration: 2.0/duration: 0.5/' "$work/short.yaml"
    run sweep "$work/short.yaml" --runs 9 --seed 5 --jobs 2 --out "$work/whole" -q
    [ $rc -eq 0 ] || fail "sweep: exit $rc: $err"
    for f in runs.csv summary.json sweep.txt figures/sweep_max_constraint.png figures/sweep_rms_error.png; do
      [ -s "$work/whole/$f" ] || fail "sweep: no $f"
    done
    rows=$(($(wc -l <"$work/whole/runs.csv") - 1))
    [ $rows -eq 9 ] || fail "sweep: expected 9 runs, got $rows"
    head -1 "$work/whole/runs.csv" | grep -q "^run,seed,mismatch\..*,disturbance_scale,status," ||
      fail "runs.csv header: $(head -1 "$work/whole/runs.csv")"
    # The same sweep on one thread writes the same runs.csv.
    run sweep "$work/short.yaml" --runs 9 --seed 5 --jobs 1 --out "$work/one" -q --no-figures
    cmp -s "$work/whole/runs.csv" "$work/one/runs.csv" || fail "runs.csv depends on --jobs"
    # Three shards by GNU parallel, merged: byte for byte the unsharded outputs.
    command -v parallel >/dev/null || fail "GNU parallel is not installed (Makefile deps)"
    parallel --will-cite -j 2 "$bin" sweep "$work/short.yaml" --runs 9 --seed 5 --shard {}/3 \
      --out "$work/shard{}" -q --no-figures ::: 1 2 3 || fail "parallel shards failed"
    run merge "$work/shard3" "$work/shard1" "$work/shard2" --out "$work/merged" -q
    [ $rc -eq 0 ] || fail "merge: exit $rc: $err"
    for f in runs.csv summary.json sweep.txt; do
      cmp -s "$work/whole/$f" "$work/merged/$f" || fail "merged $f differs from the unsharded sweep"
    done
    [ -s "$work/merged/figures/sweep_max_constraint.png" ] || fail "merge: no figures"
    # summary.json against numpy on runs.csv (an independent computation).
    /usr/bin/python3 - "$work/whole" <<'PY' || fail "summary.json disagrees with numpy"
import csv, json, sys
import numpy as np
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/runs.csv")))
summary = json.load(open(d + "/summary.json"))
assert summary["runs"] == 9 and summary["runs_in_table"] == 9, summary
phi = np.array([float(r["max_constraint_value"]) for r in rows])
assert abs(summary["constraint_held_share"] - np.mean(phi <= 0)) < 1e-15
for name, stats in summary["metrics"].items():
    v = np.array([float(r[name]) for r in rows])
    for key, p in (("min", 0), ("p50", 50), ("p95", 95), ("p99", 99), ("max", 100)):
        ref = np.percentile(v, p)
        assert abs(stats[key] - ref) <= 1e-12 * max(1.0, abs(ref)), (name, key, stats[key], ref)
PY
    # compare --runs: every method over the same runs.
    run compare "$work/short.yaml" --runs 3 --seed 5 --out "$work/cmpruns" -q \
      --methods pd+none,adaptive_super_twisting+reference_shaping
    [ $rc -eq 0 ] || fail "compare --runs: exit $rc: $err"
    head -1 "$work/cmpruns/comparison.csv" | grep -q "^method,controller,safety,runs,constraint_held_share," ||
      fail "compare --runs header: $(head -1 "$work/cmpruns/comparison.csv")"
    grep -q "^pd+none,pd,none,3," "$work/cmpruns/comparison.csv" || fail "compare --runs: no 3-run row"
    rows=$(($(wc -l <"$work/cmpruns/methods/pd+none/runs.csv") - 1))
    [ $rows -eq 3 ] || fail "compare --runs: expected 3 runs per method, got $rows"
    # the draws (first columns after the seed) are the same for both methods
    cut -d, -f1-5 "$work/cmpruns/methods/pd+none/runs.csv" >"$work/d1"
    cut -d, -f1-5 "$work/cmpruns/methods/adaptive_super_twisting+reference_shaping/runs.csv" >"$work/d2"
    cmp -s "$work/d1" "$work/d2" || fail "compare --runs: methods got different draws"
    head -c 8 "$work/cmpruns/figures/compare_sweep.png" | od -An -c | grep -q "P   N   G" ||
      fail "compare --runs: no compare_sweep.png"
    # A missing shard is refused, and nothing is written.
    run merge "$work/shard1" "$work/shard2" --out "$work/partial"
    [ $rc -eq 2 ] || fail "merge of 2 of 3 shards: exit $rc, expected 2"
    grep -q "missing" <<<"$err" || fail "merge: message does not say what is missing: $err"
    [ ! -e "$work/partial" ] || fail "merge wrote output on bad input"
    ;;
  margin_writes_outputs)
    short_scenario
    run margin "$work/short.yaml" --runs 2 --steps 2 --out "$work/m" -q
    [ $rc -eq 0 ] || fail "margin: exit $rc: $err"
    rows=$(($(wc -l <"$work/m/margin.csv") - 1))
    [ $rows -ge 2 ] && [ $rows -le 4 ] || fail "margin.csv: expected 2 to 4 tested deltas, got $rows"
    grep -q '"violation_probability_upper_95"' "$work/m/summary.json" || fail "margin summary"
    [ "$(ls "$work/m/steps" | wc -l)" -eq $rows ] || fail "one steps/ directory per delta"
    run margin "$work/short.yaml" --runs 2 --low 0.5 --high 0.1 --out "$work/m2"
    [ $rc -eq 2 ] || fail "margin --low > --high: exit $rc"
    grep -q -- "--high" <<<"$err" || fail "margin: message does not name --high: $err"
    [ ! -e "$work/m2" ] || fail "margin wrote output on bad input"
    ;;
  sweep_bad_input_exit_2)
    short_scenario
    run sweep "$work/short.yaml" --runs 0 --out "$work/s1"
    [ $rc -eq 2 ] || fail "--runs 0: exit $rc"
    run sweep "$work/short.yaml" --runs 3 --shard 4/3 --out "$work/s2"
    [ $rc -eq 2 ] || fail "--shard 4/3: exit $rc"
    grep -q -- "--shard" <<<"$err" || fail "message does not name --shard: $err"
    run sweep "$work/short.yaml" --runs 3 --shard x --out "$work/s3"
    [ $rc -eq 2 ] || fail "--shard x: exit $rc"
    run sweep "$work/short.yaml" --runs 3 --out "$work/s4" --set 'uncertainty={controller_model: {relative: 2}}'
    [ $rc -eq 2 ] || fail "relative 2: exit $rc"
    grep -q "uncertainty.controller_model.relative" <<<"$err" || fail "message: $err"
    run sweep "$work/short.yaml" --runs 3 --seed -1 --out "$work/s5"
    [ $rc -eq 2 ] || fail "--seed -1: exit $rc (it must not wrap to 2^64 - 1)"
    grep -q -- "--seed" <<<"$err" || fail "message does not name --seed: $err"
    run sweep "$work/short.yaml" --runs 3 --seed 18446744073709551616 --out "$work/s6"
    [ $rc -eq 2 ] || fail "--seed 2^64: exit $rc"
    run sweep "$work/short.yaml" --runs 1e3 --out "$work/s7"
    [ $rc -eq 2 ] || fail "--runs 1e3: exit $rc"
    for d in s1 s2 s3 s4 s5 s6 s7; do [ ! -e "$work/$d" ] || fail "$d written on bad input"; done
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
