# Sourced by the end-to-end CLI scripts (cli_test.sh, output_test.sh, merge_test.sh):
#   source "$(dirname "$0")/common.sh" CASE SAFETWIST_BINARY SOURCE_DIR
# sets case_name, bin, src and a temporary work directory removed on exit, and defines
# fail, run, mujoco_built and short_scenario.
set -u
case_name=$1
bin=$2
src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Runs the binary; sets rc, out (stdout) and err (stderr).
run() {
  "$bin" "$@" >"$work/stdout" 2>"$work/stderr"
  rc=$?
  out=$(cat "$work/stdout")
  err=$(cat "$work/stderr")
}

# mujoco_built: false if the binary was built without MuJoCo (SAFETWIST_WITH_MUJOCO=OFF; it
# then refuses a mujoco robot saying so), in which case the steps that need MuJoCo are skipped.
mujoco_built() {
  ! "$bin" check "$src/scenarios/paper-mujoco.yaml" 2>&1 | grep -q "SAFETWIST_WITH_MUJOCO=OFF"
}

# short_scenario [SECONDS]: the paper scenario cut to SECONDS (default 2) in $work/short.yaml.
short_scenario() {
  sed -e "s/^duration: 70.0 .*/duration: ${1:-2.0}/" "$src/scenarios/paper.yaml" >"$work/short.yaml"
}
