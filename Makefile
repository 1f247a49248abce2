# RiserLab top-level commands. `make demo` and `make test` are the two set-up commands of the README.
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: deps configure build demo test test-tsan test-asan test-fuzz test-stress test-long bench clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 \
	  || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The main job on the default preset: the paper's non-ideal riser fed at four times its
# solids flux (presets/riser-dense-non-ideal.toml, the preset that shows the paper's falling
# wall clusters), its first 4 s filmed headless, the window following the densest region.
demo: build
	@env -u DISPLAY $(BUILD_DIR)/bin/riser render presets/riser-dense-non-ideal.toml --until 4 --every 0.02 \
	  --zoom-at auto --frames $(BUILD_DIR)/demo/riser-dense-non-ideal/frames \
	  --movie $(BUILD_DIR)/demo/riser-dense-non-ideal/falling-wall-clusters.mp4
	@echo "demo: the movie of clusters falling along the walls is $(BUILD_DIR)/demo/riser-dense-non-ideal/falling-wall-clusters.mp4 (frames in $(BUILD_DIR)/demo/riser-dense-non-ideal/frames)"

# The default suite: every ctest label, the long physics validations too (the stress suite
# runs short), then the threaded parts under ThreadSanitizer, the engine and CLI under
# AddressSanitizer + UBSan, and the scene, override and checkpoint fuzzers.
test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory test-tsan
	@$(MAKE) --no-print-directory test-asan
	@$(MAKE) --no-print-directory test-fuzz

# The engine and CLI tests built with AddressSanitizer and UndefinedBehaviorSanitizer.
ASAN_DIR ?= $(BUILD_DIR)-asan
test-asan: deps
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRISER_SANITIZE=ON \
	  -DRISER_BUILD_RENDER=OFF -DRISER_BUILD_GUI=OFF -DRISER_BUILD_BENCH=OFF > $(ASAN_DIR).configure.log 2>&1 \
	  || (cat $(ASAN_DIR).configure.log; exit 1)
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	@cd $(ASAN_DIR) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -LE 'long|stress'

# libFuzzer on scene files, --set overrides and checkpoints (clang, with ASan + UBSan):
# FUZZ_RUNS mutated inputs each, seeded with the presets, the test scenes, the overrides the
# docs use and a real checkpoint.
FUZZ_DIR ?= $(BUILD_DIR)-fuzz
FUZZ_RUNS ?= 20000
test-fuzz: build
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRISER_FUZZ=ON \
	  -DRISER_WERROR=OFF -DRISER_BUILD_TESTS=OFF -DRISER_BUILD_RENDER=OFF -DRISER_BUILD_GUI=OFF \
	  -DRISER_BUILD_BENCH=OFF > $(FUZZ_DIR).configure.log 2>&1 || (cat $(FUZZ_DIR).configure.log; exit 1)
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target fuzz_scene fuzz_overrides fuzz_checkpoint
	@bash scripts/run-fuzzers.sh $(BUILD_DIR)/bin/riser $(FUZZ_DIR) $(FUZZ_RUNS)

# The stress suite at 20 times the default length; writes the table of docs/stability.md.
test-stress: build
	@rm -f $(BUILD_DIR)/stress-report.md
	@cd $(BUILD_DIR) && RISER_STRESS_STEPS=20 RISER_STRESS_REPORT=$(CURDIR)/$(BUILD_DIR)/stress-report.md \
	  ctest --output-on-failure -j 1 -L stress
	@echo "test-stress: the table is $(BUILD_DIR)/stress-report.md"

# Every thread RiserLab starts, built with -fsanitize=thread: the engine thread and its
# snapshot handoff, the worker pool, the frame pipeline's writer (render tests, headless)
# and the app's drawing thread (gui tests, under Xvfb). tests/tsan.supp names the libraries
# that cannot be instrumented here (Mesa, Qt, VTK's TBB back end) and why.
TSAN_DIR ?= $(BUILD_DIR)-tsan
test-tsan: deps
	@cmake -S . -B $(TSAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRISER_SANITIZE_THREAD=ON \
	  -DRISER_BUILD_BENCH=OFF > $(TSAN_DIR).configure.log 2>&1 \
	  || (cat $(TSAN_DIR).configure.log; exit 1)
	@cmake --build $(TSAN_DIR) -j $(JOBS) --target live_runner_tests render_tests gui_tests
	@cd $(TSAN_DIR) && TSAN_OPTIONS="suppressions=$(CURDIR)/tests/tsan.supp" \
	  ctest --output-on-failure -j 1 -L 'tsan|render|gui'

# The long physics validations only.
test-long: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -L long

bench: build
	@$(BUILD_DIR)/bin/riser_bench --benchmark_counters_tabular=true

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log $(BUILD_DIR)-tsan $(BUILD_DIR)-tsan.configure.log \
	  $(BUILD_DIR)-asan $(BUILD_DIR)-asan.configure.log $(BUILD_DIR)-fuzz $(BUILD_DIR)-fuzz.configure.log
