# The two commands (README): `make demo` and `make test`. Both install what is missing
# (Debian packages only), then build. BUILD_DIR and JOBS may be overridden.
BUILD_DIR ?= build
JOBS ?= 2
# MuJoCo's CMake config (libmujoco-dev) includes libqhull_r headers and calls
# find_dependency(OpenGL), which needs the GL development files (libgl-dev, libopengl-dev,
# libglx-dev) although safetwist draws nothing.
DEBIAN_PACKAGES := cmake g++ make libeigen3-dev libyaml-cpp-dev libcli11-dev \
                   libgtest-dev libgmock-dev libbenchmark-dev libnlopt-cxx-dev \
                   libmujoco-dev libqhull-dev libgl-dev libopengl-dev libglx-dev liborocos-kdl-dev \
                   parallel python3 python3-numpy python3-matplotlib

.PHONY: all deps configure build demo test benchmark clean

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

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	$(BUILD_DIR)/bin/safetwist run scenarios/paper.yaml --out out/paper --force

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

benchmark: build
	for b in $(BUILD_DIR)/benchmarks/*_benchmark; do $$b --benchmark_repetitions=5 \
	  --benchmark_report_aggregates_only=true; done

clean:
	rm -rf $(BUILD_DIR) out
