# raymcl — thin wrapper over CMake/Ninja. `make demo` and `make test` work on a fresh Debian 12
# machine as root: each installs what is missing, builds, runs.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
CTEST_FLAGS ?=

.PHONY: all deps configure build test bench demo redkitchen clean format format-check test-sanitize fuzz

all: build

deps:
	@bash scripts/deps.sh

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_FLAGS)

bench: build
	$(BUILD_DIR)/bin/raymcl-bench

demo: build
	bash scripts/demo.sh $(BUILD_DIR)

# The README's "Getting a map" loop on real Kinect frames (../shared/data/redkitchen; skips
# without it): fuse a map from one half, localize the other half in it.
redkitchen: build
	bash scripts/redkitchen.sh $(BUILD_DIR)

# ASan + UBSan: the first report fails the test (halt_on_error), leaks too; the only suppressions
# are third-party leaks, each documented in tests/lsan_suppressions.txt.
# (Leak checking is ASan's default; not forced here so that raymcl-openni2 can turn it off for
# OpenNI2's drivers, see tools/openni2/main.cpp.)
SANITIZER_ENV = ASAN_OPTIONS=halt_on_error=1:detect_stack_use_after_return=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan_suppressions.txt:print_suppressions=0
test-sanitize:
	$(SANITIZER_ENV) $(MAKE) test BUILD_DIR=build-sanitize CMAKE_FLAGS="-DRAYMCL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo"

# libFuzzer targets (tests/fuzz/README.md), built with clang + ASan + UBSan in FUZZ_DIR, each run
# for FUZZ_SECONDS; `make fuzz FUZZ_TARGETS="mesh config"` runs a subset;
# `make fuzz FUZZ_DIR=build-fuzz-ubsan FUZZ_SANITIZERS=undefined FUZZ_TARGETS=mesh` is the
# 15x faster UBSan-only mesh run (tests/fuzz/README.md).
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
FUZZ_RUNS ?=
FUZZ_SANITIZERS ?= address,undefined
fuzz: deps
	cmake -S . -B $(FUZZ_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_CXX_COMPILER=clang++ -DRAYMCL_FUZZ=ON -DRAYMCL_FUZZ_SANITIZERS=$(FUZZ_SANITIZERS) \
	  -DRAYMCL_BUILD_TESTS=OFF -DRAYMCL_BUILD_TOOLS=OFF
	cmake --build $(FUZZ_DIR) -j $(JOBS)
	FUZZ_RUNS=$(FUZZ_RUNS) bash tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# Every tracked C++ file through clang-format (.clang-format); format-check fails on a diff.
format: deps
	git ls-files -- '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

format-check: deps
	@bash scripts/check_format.sh

clean:
	rm -rf $(BUILD_DIR)
