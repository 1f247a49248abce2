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

demo: build
	@$(BUILD_DIR)/bin/riser run presets/granular-gas.toml --out $(BUILD_DIR)/demo/granular-gas
	@echo "demo: outputs are in $(BUILD_DIR)/demo/granular-gas (summary.json, timeseries.csv, particles.csv)"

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
