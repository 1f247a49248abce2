# Benchmarks (Google Benchmark), run by `make bench`; never part of the test suite.
add_executable(riser_bench bench_granular_gas.cpp bench_gas.cpp bench_pressure.cpp bench_worker_pool.cpp bench_coupling.cpp
                           bench_memory.cpp)
target_link_libraries(riser_bench PRIVATE riser_engine riser_options benchmark::benchmark)
if(RISER_BUILD_RENDER)
  target_sources(riser_bench PRIVATE bench_render.cpp)
  target_include_directories(riser_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(riser_bench PRIVATE riser_render riser_osmesa)
  vtk_module_autoinit(TARGETS riser_bench MODULES ${RISER_VTK_LIBRARIES})
endif()
