include(GoogleTest)

# Fast tests of the engine and the CLI (run by `make test`).
add_executable(engine_tests
  test_batch_means.cpp
  test_bouncing_ball.cpp
  test_checkpoint.cpp
  test_clusters.cpp
  test_collision_model.cpp
  test_collision_time.cpp
  test_coupling.cpp
  test_dense_bed.cpp
  test_event_driver.cpp
  test_event_heap.cpp
  test_feed.cpp
  test_gas_coupling.cpp
  test_gas_solver.cpp
  test_live_runner.cpp
  test_haff.cpp
  test_particle_forces.cpp
  test_scene_loader.cpp
  test_void_fraction.cpp
  test_wall_impacts.cpp
)
target_link_libraries(engine_tests PRIVATE riser_engine riser_options GTest::gtest_main)
target_compile_definitions(engine_tests PRIVATE RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets"
                                                RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

add_executable(cli_tests test_cli.cpp)
target_link_libraries(cli_tests PRIVATE riser_options GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE RISER_CLI="$<TARGET_FILE:riser>"
                                             RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets"
                                             RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(cli_tests riser)
if(RISER_BUILD_RENDER)
  target_compile_definitions(cli_tests PRIVATE RISER_WITH_RENDER=1)
endif()
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# The long physics validations: `make test-long` (ctest -L long); `make test` leaves them out.
add_executable(long_validations long_validations.cpp)
target_link_libraries(long_validations PRIVATE riser_engine riser_options GTest::gtest_main)
gtest_discover_tests(long_validations DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 1200)

# The render library through OSMesa, with DISPLAY unset: it must not need an X server.
if(RISER_BUILD_RENDER)
  add_executable(render_tests test_render.cpp)
  target_link_libraries(render_tests PRIVATE riser_render riser_osmesa riser_options GTest::gtest_main)
  target_compile_definitions(render_tests PRIVATE RISER_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
  vtk_module_autoinit(TARGETS render_tests MODULES ${RISER_VTK_LIBRARIES})
  gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render)
endif()
