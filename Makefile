# RiserLab top-level commands. `make demo` and `make test` are the two set-up commands of the README.
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: deps configure build demo test test-long bench clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 \
	  || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The main job on the default preset: the paper's non-ideal riser, its first 3 s filmed
# headless (about 3 minutes on 2 cores).
demo: build
	@env -u DISPLAY $(BUILD_DIR)/bin/riser render presets/riser-non-ideal.toml --until 3 --every 0.02 \
	  --frames $(BUILD_DIR)/demo/riser-non-ideal/frames --movie $(BUILD_DIR)/demo/riser-non-ideal/clusters.mp4
	@echo "demo: the cluster movie is $(BUILD_DIR)/demo/riser-non-ideal/clusters.mp4 (frames in $(BUILD_DIR)/demo/riser-non-ideal/frames)"

# The default suite: everything except the long physics validations (label `long`).
test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -LE long

# The long physics validations only.
test-long: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -L long

bench: build
	@$(BUILD_DIR)/bin/riser_bench --benchmark_counters_tabular=true

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log
