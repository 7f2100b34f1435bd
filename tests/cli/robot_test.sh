#!/usr/bin/env bash
# robot_test.sh CASE SAFETWIST_BINARY SOURCE_DIR: `safetwist robot` and the limits a scenario
# takes from the robot file (from_model), end to end as a user runs them. Exit 77 (skipped)
# in a build without MuJoCo.
source "$(dirname "$0")/common.sh" "$@"
mujoco_built || exit 77

# expect_line TEXT REGEX: TEXT has a line matching REGEX (extended).
expect_line() {
  grep -q -E "$2" <<<"$1" || fail "no line matching '$2' in:
$1"
}

case $case_name in
  robot_prints_the_file)
    run robot "$src/models/panda.xml"
    [ $rc -eq 0 ] || fail "panda.xml: exit $rc: $err"
    expect_line "$out" "panda.xml: MJCF, read by robot type mujoco; 7 joints, 9 bodies"
    expect_line "$out" "^  q4  panda_joint4  hinge  -3.0718  -0.0698  none      none    rad, rad/s, N m$"
    expect_line "$out" "MJCF declares no joint velocity limits"
    expect_line "$out" "^  panda_link1  panda_link0  4.97068$"
    expect_line "$out" "^  flange  panda_link7$"
    expect_line "$out" "^  motor7  panda_joint7  motor$"
    run robot "$src/models/panda.urdf"
    [ $rc -eq 0 ] || fail "panda.urdf: exit $rc: $err"
    expect_line "$out" "panda.urdf: URDF, read by robot type mujoco; 7 joints, 8 bodies \(16.0621 kg\)"
    # The URDF's <limit velocity effort>: 2.175 rad/s and 87 N m on joints 1-4, 2.61 and 12 on 5-7.
    expect_line "$out" "^  q1  panda_joint1  hinge  -2.8973  2.8973   2.175     87      rad, rad/s, N m$"
    expect_line "$out" "^  q6  panda_joint6  hinge  -0.0175  3.7525   2.61      12      rad, rad/s, N m$"
    expect_line "$out" "^  none \(MuJoCo merges"
    ;;
  robot_bad_input_exit_2)
    run robot "$work/nope.urdf"
    [ $rc -eq 2 ] || fail "missing file: exit $rc, expected 2"
    grep -q "nope.urdf: no such robot file" <<<"$err" || fail "missing file: message: $err"
    mkdir "$work/dir.xml"
    run robot "$work/dir.xml"
    [ $rc -eq 2 ] || fail "directory: exit $rc, expected 2"
    grep -q "dir.xml" <<<"$err" || fail "directory: message: $err"
    echo "<mujoco><worldbody>" >"$work/broken.xml"
    run robot "$work/broken.xml"
    [ $rc -eq 2 ] || fail "unreadable model: exit $rc, expected 2"
    grep -q "broken.xml: cannot load" <<<"$err" || fail "unreadable model: message: $err"
    run robot "$src/models/panda.xml" --type planar_arm
    [ $rc -eq 2 ] || fail "--type planar_arm: exit $rc, expected 2"
    grep -q "reads no file" <<<"$err" || fail "--type planar_arm: message: $err"
    cp "$src/models/panda.urdf" "$work/panda.sdf"
    run robot "$work/panda.sdf"
    [ $rc -eq 2 ] || fail "unknown extension: exit $rc, expected 2"
    grep -q "give --type" <<<"$err" || fail "unknown extension: message: $err"
    [ -z "$out" ] || fail "bad input printed on stdout: $out"
    ;;
  robot_scenario_checks_and_runs)
    for model in panda.xml panda.urdf; do
      run robot "$src/models/$model" --scenario
      [ $rc -eq 0 ] || fail "$model --scenario: exit $rc: $err"
      printf '%s\n' "$out" >"$work/start.yaml"
      grep -q "from_model: position_limits, margin: 0.05" "$work/start.yaml" || fail "$model: no position limits: $out"
      run check "$work/start.yaml"
      [ $rc -eq 0 ] || fail "$model: check: exit $rc: $err"
      expect_line "$out" "^    q4  panda_joint4  \[-3.0218, -0.1198\]"
      run run "$work/start.yaml" --out "$work/out-$model" --no-figures
      [ $rc -eq 0 ] || fail "$model: run: exit $rc: $err"
      expect_line "$out" "hard constraints held"
      grep -q '"limits_from_model"' "$work/out-$model/summary.json" || fail "$model: summary.json lacks limits_from_model"
      # The 14 generated constraints, in summary.json and as phi columns of the log.
      grep -q '"constraints": \[' "$work/out-$model/summary.json" || fail "$model: no constraints"
      head -1 "$work/out-$model/log.csv" | grep -q ',phi14' || fail "$model: no phi14 column"
    done
    # The URDF has velocity and effort limits: they are taken too.
    grep -q '"kept_by": "reference_governor"' "$work/out-panda.urdf/summary.json" || fail "urdf: velocity limits not kept"
    grep -q '"torque_limit": \[87, 87, 87, 87, 12, 12, 12\]' "$work/out-panda.urdf/summary.json" ||
      fail "urdf: torque limits: $(grep torque_limit "$work/out-panda.urdf/summary.json")"
    ;;
  from_model_errors_exit_2)
    run robot "$src/models/panda.xml" --scenario
    printf '%s\n' "$out" >"$work/start.yaml"
    # MJCF has no velocity limits: the entry names the joint and what to write instead.
    sed -e 's/^safety: {method: reference_governor}/  - {from_model: velocity_limits}\nsafety: {method: reference_governor}/' \
      "$work/start.yaml" >"$work/velocity.yaml"
    run run "$work/velocity.yaml" --out "$work/o1" --no-figures
    [ $rc -eq 2 ] || fail "velocity on MJCF: exit $rc, expected 2: $err"
    grep -q "velocity.yaml:[0-9]*:[0-9]*: constraints\[2\].from_model: joint 'panda_joint1' (q1) has no velocity limit" <<<"$err" ||
      fail "velocity on MJCF: message: $err"
    [ ! -e "$work/o1" ] || fail "velocity on MJCF: output written"
    # A margin that empties joint 4's range (3.002 rad wide).
    run run "$work/start.yaml" --out "$work/o2" --no-figures --set 'constraints=[{from_model: position_limits, margin: 1.6}]'
    [ $rc -eq 2 ] || fail "margin: exit $rc, expected 2: $err"
    grep -q "margin of 1.6 on both sides leaves nothing of joint 'panda_joint4' (q4)" <<<"$err" || fail "margin: message: $err"
    [ ! -e "$work/o2" ] || fail "margin: output written"
    # workspace: on the Panda.
    printf 'workspace: [{normal: [0, 1], offset: 0.5, lengths: [0.3, 0.3, 0.3, 0.3, 0.1, 0.1, 0.1]}]\n' >>"$work/start.yaml"
    run check "$work/start.yaml"
    [ $rc -eq 2 ] || fail "workspace on the Panda: exit $rc, expected 2"
    grep -q "start.yaml:[0-9]*:[0-9]*: workspace: the workspace barrier is the tip of a planar arm" <<<"$err" ||
      fail "workspace: message: $err"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
