# Benchmarks (Google Benchmark), run by `make bench`; never part of the test suite.
add_executable(riser_bench bench_granular_gas.cpp bench_gas.cpp bench_coupling.cpp)
target_link_libraries(riser_bench PRIVATE riser_engine riser_options benchmark::benchmark)
