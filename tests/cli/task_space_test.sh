#!/usr/bin/env bash
# task_space_test.sh CASE SAFETWIST_BINARY SOURCE_DIR: the task-space keys through the CLI.
source "$(dirname "$0")/common.sh" "$@"

# panda_scenario FILE: the Panda's hand (a 5 cm sphere about the flange) 2 cm above a table.
panda_scenario() {
  cat >"$1" <<YAML
name: case
duration: 0.2
control_rate: 1000.0
integrator: {method: rk4, substeps: 1}
robot: {type: mujoco, file: $src/models/panda.xml}
controller_model: {type: mujoco, file: $src/models/panda.xml}
initial_state:
  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]
trajectory: {type: paper, amplitude: [0.3, 0.4, 0.2, 0.3, 0.2, 0.2, 0.2], start: 0.5, omega: 1.5, half_cycles: 2, offset: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]}
controller: {type: adaptive_super_twisting, c: 50, alpha: 30, rho: 50, kappa: 0.01, sigma0: 0.2, gamma_min: 0}
robot_geometry:
  hand: {site: flange, radius: 0.05}
obstacles:
  table: {type: half_space, normal: [0, 0, 1], offset: 0.3}
collision:
  - {robot: hand, obstacle: table, margin: 0.02}
safety: {method: reference_governor}
YAML
}

case $case_name in
  task_space_bad_input_exit_2)
    mujoco_built || exit 77
    mkdir "$work/cwd"
    cd "$work/cwd" || fail "cd"
    panda_scenario "$work/good.yaml"
    run check "$work/good.yaml"
    [ $rc -eq 0 ] || fail "the base scenario: exit $rc: $err"
    # an unknown site: file:line:column, the names that exist, did-you-mean
    sed -e 's/site: flange/site: flang/' "$work/good.yaml" >"$work/site.yaml"
    run run "$work/site.yaml" --out "$work/o1"
    [ $rc -eq 2 ] || fail "unknown site: exit $rc, expected 2"
    grep -q "site.yaml:12:16: robot_geometry.hand.site: no site 'flang'" <<<"$err" ||
      fail "unknown site: message: $err"
    grep -q "(sites: flange)" <<<"$err" || fail "unknown site: no list of sites: $err"
    grep -q "did you mean 'flange'?" <<<"$err" || fail "unknown site: no did-you-mean: $err"
    [ ! -e "$work/o1" ] || fail "unknown site: output directory was created"
    # a start inside the table: the pair and its distance
    sed -e 's/offset: 0.3}/offset: 0.6}/' "$work/good.yaml" >"$work/inside.yaml"
    run run "$work/inside.yaml" --out "$work/o2"
    [ $rc -eq 2 ] || fail "start in collision: exit $rc, expected 2"
    grep -q "inside.yaml:8:3: initial_state.q: puts 'hand' and 'table' -0.0560[0-9]* m apart" \
      <<<"$err" || fail "start in collision: message: $err"
    [ ! -e "$work/o2" ] || fail "start in collision: output directory was created"
    [ -z "$(ls -A "$work/cwd")" ] || fail "stray files in the working directory: $(ls -A "$work/cwd")"
    ;;
  *) fail "unknown case $case_name" ;;
esac
