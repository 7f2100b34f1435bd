# The two commands (README): `make demo` and `make test`. Both install what is missing
# (Debian packages with apt-get, then the pinned PyPI wheels of deps/pypi-requirements.txt
# into the project's environment .venv), then build. BUILD_DIR and JOBS may be overridden.
# Packages are fetched only here, during make; nothing is downloaded at run time.
BUILD_DIR ?= build
JOBS ?= 2
DEBIAN_PACKAGES := cmake g++ make libeigen3-dev libyaml-cpp-dev libcli11-dev \
                   libgtest-dev libgmock-dev libbenchmark-dev libnlopt-cxx-dev \
                   liborocos-kdl-dev \
                   parallel python3 python3-venv python3-numpy python3-matplotlib \
                   python3-dev pybind11-dev python3-pytest

.PHONY: all deps pypi-deps configure build demo test python bench benchmark clean

all: build

# Installs the Debian packages that are not installed yet (apt-get; root or sudo).
deps:
	@missing=""; for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# The PyPI wheels (MuJoCo, Pinocchio, example-robot-data; deps/README.md) in .venv, made
# with Debian's python3; rebuilt from scratch when the pins change. --no-deps: exactly the
# listed files, and `pip check` proves the list complete.
VENV := .venv
PYPI_REQUIREMENTS := deps/pypi-requirements.txt

$(VENV)/.installed: $(PYPI_REQUIREMENTS) | deps
	rm -rf $(VENV)
	/usr/bin/python3 -m venv $(VENV)
	$(VENV)/bin/pip install --no-input --disable-pip-version-check -q --no-deps \
	  -r $(PYPI_REQUIREMENTS)
	$(VENV)/bin/pip check --disable-pip-version-check
	touch $@

pypi-deps: deps $(VENV)/.installed

configure: pypi-deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	$(BUILD_DIR)/bin/safetwist run scenarios/paper.yaml --out out/paper --force

# `make python`: the Python package in $(BUILD_DIR)/python (README "Python"), for
# PYTHONPATH=$(BUILD_DIR)/python /usr/bin/python3 (`make build` builds it too).
python: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target _safetwist
	@echo "use it with: PYTHONPATH=$(BUILD_DIR)/python /usr/bin/python3"

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# `make bench` (README "Performance"): every benchmark program, BENCH_REPETITIONS
# repetitions, medians and ratios to the anchors of the same run on the console, and
# Google Benchmark's JSON in out/bench/. Release build: -O3 -DNDEBUG, no -march, no
# -ffast-math.
BENCH_REPETITIONS ?= 5
bench: build
	mkdir -p out/bench
	for b in $(BUILD_DIR)/benchmarks/*_benchmark; do \
	  $$b --benchmark_repetitions=$(BENCH_REPETITIONS) --benchmark_report_aggregates_only=true \
	    --benchmark_out=out/bench/$$(basename $$b).json --benchmark_out_format=json || exit 1; \
	done

benchmark: bench

clean:
	rm -rf $(BUILD_DIR) out

# ---- engineering checks (README "Engineering checks") ----------------------------------
# `make sanitize`: the whole test suite built with AddressSanitizer (LeakSanitizer included)
# and UndefinedBehaviorSanitizer (gcc, -O1 -g, assertions on) in SANITIZE_BUILD_DIR, run by
# ctest; any finding aborts the test that made it, so the target fails. Warnings are not
# errors there (-fsanitize makes gcc's flow warnings noisier; the normal build polices them).
# sanitizers/lsan.supp lists the leaks in third-party code, each with its reason.
# detect_stack_use_after_return is off: its fake stacks made the one-hour runs
# (tests/scenario/long_run_test.cpp) 3x slower and grew their VmRSS by 8 MB.
SANITIZE_BUILD_DIR ?= build-asan
SANITIZE_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer \
                  -fno-sanitize-recover=undefined
SANITIZE_ENV := \
  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/sanitizers/lsan.supp:print_suppressions=0
# Left out under the sanitizers: the 2 s joint-limit run on each of 10 example-robot-data arms
# with both backends (33 s in the release build, minutes at -O1 with ASan; its code paths,
# the scenario loop on MuJoCo and Pinocchio models, run in the other tests too).
SANITIZE_EXCLUDE ?= RobotFiles.AJointLimitScenarioOnEachArmKeepsTheFilesLimits

.PHONY: sanitize tidy tidy-deps

sanitize: pypi-deps
	cmake -S . -B $(SANITIZE_BUILD_DIR) -DCMAKE_BUILD_TYPE=Debug \
	  -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
	  -DSAFETWIST_WERROR=OFF -DSAFETWIST_BUILD_BENCHMARKS=OFF -DSAFETWIST_BUILD_PYTHON=OFF
	cmake --build $(SANITIZE_BUILD_DIR) -j $(JOBS)
	$(SANITIZE_ENV) ctest --test-dir $(SANITIZE_BUILD_DIR) --output-on-failure -j $(JOBS) \
	  -E '$(SANITIZE_EXCLUDE)'

# `make tsan`: the threaded code under ThreadSanitizer (gcc -fsanitize=thread, -O1 -g,
# assertions on) in TSAN_BUILD_DIR, only the targets it needs: the sweep's worker threads
# (tests/scenario/sweep_test.cpp, jobs = 2, and the CLI's `sweep --jobs 2`), MuJoCo's
# per-thread error handler (tests/mujoco/engine_errors_test.cpp) and run/compare/sweep
# from several Python threads at once (tests/python/test_threads.py: the extension built
# with TSan, loaded into Debian's python3 with libtsan preloaded, which TSan needs to start
# before anything else). Any report fails the target (halt_on_error; exit code 66).
# sanitizers/tsan.supp lists suppressions with their reasons (none today).
TSAN_PACKAGES := libtsan2
TSAN_BUILD_DIR ?= build-tsan
TSAN_FLAGS := -fsanitize=thread -fno-omit-frame-pointer
TSAN_ENV := TSAN_OPTIONS=halt_on_error=1:exitcode=66:second_deadlock_stack=1:$\
suppressions=$(CURDIR)/sanitizers/tsan.supp
TSAN_TESTS := ^(Sweep|MujocoEngineGuard[.]|cli[.]sweep_shards)
# Without Pinocchio (no threaded code of safetwist's reaches it): its one translation unit is
# the slowest to compile, and .ci/run is kept under 45 minutes.

.PHONY: tsan tsan-deps

tsan-deps:
	@$(MAKE) --no-print-directory deps DEBIAN_PACKAGES="$(DEBIAN_PACKAGES) $(TSAN_PACKAGES)"

tsan: tsan-deps pypi-deps
	cmake -S . -B $(TSAN_BUILD_DIR) -DCMAKE_BUILD_TYPE=Debug \
	  -DCMAKE_CXX_FLAGS="$(TSAN_FLAGS)" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
	  -DSAFETWIST_WERROR=OFF -DSAFETWIST_BUILD_BENCHMARKS=OFF -DSAFETWIST_WITH_PINOCCHIO=OFF
	cmake --build $(TSAN_BUILD_DIR) -j $(JOBS) \
	  --target test_scenario test_mujoco safetwist_cli _safetwist
	$(TSAN_ENV) ctest --test-dir $(TSAN_BUILD_DIR) --output-on-failure -j $(JOBS) -R '$(TSAN_TESTS)'
	$(TSAN_ENV) LD_PRELOAD=$$(gcc -print-file-name=libtsan.so) SAFETWIST_TSAN=1 \
	  PYTHONPATH=$(TSAN_BUILD_DIR)/python PYTHONDONTWRITEBYTECODE=1 \
	  /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python/test_threads.py
	@echo "make tsan: no ThreadSanitizer report"

# `make tidy`: clang-tidy 14 with .clang-tidy over every .cpp file of the project (those in
# the compile database of TIDY_BUILD_DIR, which is configured, not built), JOBS at a time.
# Any finding is an error (WarningsAsErrors), so the target fails. The compile commands are
# gcc's; clang ignores the warning options it does not know (-Wno-unknown-warning-option).
TIDY_PACKAGES := clang-tidy
TIDY_BUILD_DIR ?= build-tidy

tidy-deps:
	@$(MAKE) --no-print-directory deps DEBIAN_PACKAGES="$(DEBIAN_PACKAGES) $(TIDY_PACKAGES)"

tidy: tidy-deps pypi-deps
	cmake -S . -B $(TIDY_BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
	@grep -o '"file": "[^"]*"' $(TIDY_BUILD_DIR)/compile_commands.json | cut -d'"' -f4 | \
	  sort -u | xargs -P $(JOBS) -n 1 clang-tidy-14 -p $(TIDY_BUILD_DIR) --quiet \
	    --extra-arg=-Wno-unknown-warning-option \
	  || { echo "make tidy: clang-tidy found problems (above)"; exit 1; }
	@echo "make tidy: clean"

# `make nomujoco`: the build without MuJoCo (SAFETWIST_WITH_MUJOCO=OFF; README "Build") in
# NOMUJOCO_BUILD_DIR, with MuJoCo's CMake package made unfindable so that any use of it
# fails the configure (CMake's warning that CMAKE_DISABLE_FIND_PACKAGE_mujoco was not used
# says that nothing looked for it), then its ctest (the tests that need MuJoCo are not built
# or are skipped). The benchmarks are left out: they are only built, never run, by ctest.
# About 10 min from an empty directory on 2 cores.
NOMUJOCO_BUILD_DIR ?= build-nomujoco

.PHONY: nomujoco

nomujoco: deps
	cmake -S . -B $(NOMUJOCO_BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DSAFETWIST_WITH_MUJOCO=OFF \
	  -DSAFETWIST_WITH_PINOCCHIO=OFF -DCMAKE_DISABLE_FIND_PACKAGE_pinocchio=ON \
	  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DSAFETWIST_BUILD_BENCHMARKS=OFF
	cmake --build $(NOMUJOCO_BUILD_DIR) -j $(JOBS)
	ctest --test-dir $(NOMUJOCO_BUILD_DIR) --output-on-failure -j $(JOBS)

# `make format` rewrites the project's C++ files (FORMAT_FILES: the .cpp and .hpp files of
# the directories below; the fuzz corpora hold none) with Debian's clang-format 14 and the
# committed .clang-format; `make format-check` changes nothing and fails, listing the files
# that `make format` would change.
FORMAT_PACKAGES := clang-format
CLANG_FORMAT := clang-format-14
FORMAT_DIRS := apps benchmarks bindings fuzz include src tests
FORMAT_FILES = $(shell find $(FORMAT_DIRS) -type f \( -name '*.cpp' -o -name '*.hpp' \) \
                 -not -path 'fuzz/corpus/*' | LC_ALL=C sort)

.PHONY: format format-check format-deps

format-deps:
	@$(MAKE) --no-print-directory deps DEBIAN_PACKAGES="$(DEBIAN_PACKAGES) $(FORMAT_PACKAGES)"

format: format-deps
	$(CLANG_FORMAT) -i --style=file $(FORMAT_FILES)

format-check: format-deps
	@changed=""; for f in $(FORMAT_FILES); do \
	  $(CLANG_FORMAT) --style=file "$$f" | cmp -s - "$$f" || changed="$$changed $$f"; \
	done; \
	if [ -n "$$changed" ]; then \
	  echo "make format-check: $(CLANG_FORMAT) (.clang-format) would change:"; \
	  for f in $$changed; do echo "  $$f"; done; \
	  echo "make format-check: run 'make format'"; exit 1; \
	fi; \
	echo "make format-check: $(words $(FORMAT_FILES)) files formatted"

# ---- fuzzing (fuzz/README.md) ----------------------------------------------------------
# `make fuzz` builds the libFuzzer targets with clang (ASan + UBSan; the library is
# instrumented too) in FUZZ_BUILD_DIR and runs each for FUZZ_SECONDS on its committed corpus
# fuzz/corpus/<target>/. New inputs go to FUZZ_WORK_DIR/<target>/new (not the repository).
# It fails if a target finds a crash, a sanitizer error, a violated property, a timeout or
# an out-of-memory; the input is then in FUZZ_WORK_DIR/<target>/artifacts/.
# `make fuzz-merge` adds the new inputs that reach new coverage edges (-use_counters=0: hit
# counts do not count, which keeps the corpus small) to the committed corpus.
FUZZ_PACKAGES := clang libclang-rt-14-dev
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_WORK_DIR ?= $(FUZZ_BUILD_DIR)/work
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := scenario_loader projection csv_trajectory set_override merge_readers model_loader
FUZZ_FLAGS ?=
# Absolute paths: the loader's fuzzer changes to scenarios/ (relative robot and CSV files).
FUZZ_WORK_ABS = $(abspath $(FUZZ_WORK_DIR))

# Without Pinocchio: no fuzzer reaches it (its URDF parsing is urdfdom's), and its CMake config
# asks for OpenMP, which clang has only with libomp-dev.
.PHONY: fuzz-deps fuzz-build fuzz fuzz-merge

fuzz-deps:
	@$(MAKE) --no-print-directory deps DEBIAN_PACKAGES="$(DEBIAN_PACKAGES) $(FUZZ_PACKAGES)"

fuzz-build: fuzz-deps pypi-deps
	cmake -S . -B $(FUZZ_BUILD_DIR) -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
	  -DSAFETWIST_BUILD_FUZZERS=ON -DSAFETWIST_BUILD_TESTS=OFF -DSAFETWIST_BUILD_APPS=OFF \
	  -DSAFETWIST_BUILD_BENCHMARKS=OFF -DSAFETWIST_BUILD_PYTHON=OFF -DSAFETWIST_WITH_PINOCCHIO=OFF
	cmake --build $(FUZZ_BUILD_DIR) -j $(JOBS) --target $(addsuffix _fuzzer,$(FUZZ_TARGETS))

fuzz: fuzz-build
	@status=0; for t in $(FUZZ_TARGETS); do \
	  work=$(FUZZ_WORK_ABS)/$$t; mkdir -p $$work/new $$work/artifacts; \
	  echo "fuzz: $$t for $(FUZZ_SECONDS) s (log: $$work/log.txt)"; \
	  if $(abspath $(FUZZ_BUILD_DIR))/fuzz/$${t}_fuzzer -max_total_time=$(FUZZ_SECONDS) -timeout=10 \
	       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=$$work/artifacts/ \
	       $$(test -f fuzz/$$t.dict && echo -dict=$(CURDIR)/fuzz/$$t.dict) \
	       $(FUZZ_FLAGS) $$work/new $(CURDIR)/fuzz/corpus/$$t > $$work/log.txt 2>&1; then \
	    grep -E "DONE|stat::number_of_executed_units|stat::peak_rss_mb" $$work/log.txt; \
	  else \
	    status=1; tail -n 60 $$work/log.txt; \
	    echo "fuzz: $$t FAILED; the input is in $$work/artifacts/"; \
	  fi; \
	done; exit $$status

fuzz-merge: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  work=$(FUZZ_WORK_ABS)/$$t; mkdir -p $$work/new; \
	  $(abspath $(FUZZ_BUILD_DIR))/fuzz/$${t}_fuzzer -merge=1 -use_counters=0 \
	    -merge_control_file=$$work/merge-control.txt \
	    $(CURDIR)/fuzz/corpus/$$t $$work/new > $$work/merge.log 2>&1 \
	    || { tail -n 30 $$work/merge.log; exit 1; }; \
	  echo "fuzz-merge: $$t: $$(grep -Eo 'MERGE-OUTER: [0-9]+ new files' $$work/merge.log)"; \
	done; du -sh --apparent-size $(addprefix fuzz/corpus/,$(FUZZ_TARGETS))

# ---- the Python package (README "Python package") --------------------------------------
# `make pip-check`: `pip install .` (pyproject.toml: scikit-build-core builds the extension
# and the CLI, without tests or benchmarks) into a fresh environment PIP_CHECK_VENV made
# with Debian's python3, every package at the version of deps/pip-check-constraints.txt
# (PIP_CONSTRAINT: the isolated build environment's too), plus pytest; then the Python tests
# (tests/python, as ctest's python.pytest runs them) with that environment's python and its
# `safetwist` command, without PYTHONPATH, from outside the source tree;
# tests/python/test_packaging.py checks that they used the installed copy (SAFETWIST_INSTALLED).
# The pip log is PIP_CHECK_DIR/install.log. Not part of `make test`.
PIP_CHECK_DIR ?= $(BUILD_DIR)/pip-check
PIP_CHECK_VENV = $(abspath $(PIP_CHECK_DIR))/venv

.PHONY: pip-check

pip-check: deps
	rm -rf $(PIP_CHECK_VENV)
	mkdir -p $(PIP_CHECK_DIR)
	/usr/bin/python3 -m venv $(PIP_CHECK_VENV)
	@echo "pip-check: pip install . pytest into $(PIP_CHECK_VENV) (log: $(PIP_CHECK_DIR)/install.log)"
	@PIP_CONSTRAINT=$(CURDIR)/deps/pip-check-constraints.txt CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) \
	  $(PIP_CHECK_VENV)/bin/pip install --no-input --disable-pip-version-check -v . pytest \
	  > $(PIP_CHECK_DIR)/install.log 2>&1 \
	  || { tail -n 80 $(PIP_CHECK_DIR)/install.log; echo "pip-check: pip install failed"; exit 1; }
	$(PIP_CHECK_VENV)/bin/pip check --disable-pip-version-check
	cd $(PIP_CHECK_DIR) && env -u PYTHONPATH SAFETWIST_INSTALLED=$(PIP_CHECK_VENV) \
	  SAFETWIST_CLI=$(PIP_CHECK_VENV)/bin/safetwist PYTHONDONTWRITEBYTECODE=1 \
	  $(PIP_CHECK_VENV)/bin/python -m pytest -q -p no:cacheprovider \
	    --ignore=$(CURDIR)/tests/python/test_threads.py $(CURDIR)/tests/python
