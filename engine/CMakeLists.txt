# The engine: plain C++ (no Qt, no VTK). Scene files through toml++, outputs through fmt and
# nlohmann-json.
add_library(riser_engine STATIC
  atomic_file.cpp
  banded_spd_solver.cpp
  calendar_queue.cpp
  checkpoint.cpp
  cell_grid.cpp
  clusters.cpp
  collision_model.cpp
  count_dispersion.cpp
  coupling.cpp
  diagnostics.cpp
  domain.cpp
  event_driver.cpp
  event_heap.cpp
  gas_solver.cpp
  live_runner.cpp
  particle_forces.cpp
  placement.cpp
  pressure_correction.cpp
  split_band_solver.cpp
  particle_profiles.cpp
  run_recorder.cpp
  scene_loader.cpp
  simulation.cpp
  snapshot.cpp
  stability.cpp
  void_fraction.cpp
  worker_pool.cpp
)
target_include_directories(riser_engine PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(riser_engine
  PUBLIC fmt::fmt Eigen3::Eigen Threads::Threads mvec
  PRIVATE riser_options tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ZLIB::ZLIB LAPACK::LAPACK)
