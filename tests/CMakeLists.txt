include(GoogleTest)

# Fast tests of the engine and the CLI (run by `make test`).
add_executable(engine_tests
  test_batch_means.cpp
  test_bouncing_ball.cpp
  test_branchless.cpp
  test_checkpoint.cpp
  test_clusters.cpp
  test_collision_model.cpp
  test_collision_time.cpp
  test_count_dispersion.cpp
  test_coupling.cpp
  test_dense_bed.cpp
  test_event_driver.cpp
  test_event_heap.cpp
  test_huge_page_allocator.cpp
  test_feed.cpp
  test_gas_coupling.cpp
  test_gas_solver.cpp
  test_pressure_correction.cpp
  test_haff.cpp
  test_particle_forces.cpp
  test_particle_profiles.cpp
  test_scene_loader.cpp
  test_snapshot.cpp
  test_stability.cpp
  test_void_fraction.cpp
  test_wall_impacts.cpp
  test_live_parameters.cpp
)
target_link_libraries(engine_tests PRIVATE riser_engine riser_options GTest::gtest_main)
target_compile_definitions(engine_tests PRIVATE RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets"
                                                RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

add_executable(cli_tests test_cli.cpp)
target_link_libraries(cli_tests PRIVATE riser_engine riser_options GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE RISER_CLI="$<TARGET_FILE:riser>"
                                             RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets"
                                             RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(cli_tests riser)
if(RISER_BUILD_RENDER)
  target_compile_definitions(cli_tests PRIVATE RISER_WITH_RENDER=1)
endif()
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# The threaded parts alone (the engine/GUI handoff, the worker pool and the loops shared
# among its threads), for the ThreadSanitizer build (make test-tsan).
add_executable(live_runner_tests test_live_runner.cpp test_threads.cpp)
target_link_libraries(live_runner_tests PRIVATE riser_engine riser_options GTest::gtest_main)
target_compile_definitions(live_runner_tests PRIVATE RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                                     RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets")
if(RISER_SANITIZE_THREAD)
  gtest_discover_tests(live_runner_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS tsan
                       ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1 second_deadlock_stack=1")
else()
  gtest_discover_tests(live_runner_tests DISCOVERY_TIMEOUT 60)
endif()

# The long physics validations: `make test-long` (ctest -L long); `make test` leaves them out.
add_executable(long_validations long_validations.cpp)
target_link_libraries(long_validations PRIVATE riser_engine riser_options GTest::gtest_main)
target_compile_definitions(long_validations PRIVATE RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(long_validations DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 1200)

# The render library through OSMesa, with DISPLAY unset: it must not need an X server.
if(RISER_BUILD_RENDER)
  add_executable(render_tests test_render.cpp)
  target_link_libraries(render_tests PRIVATE riser_render riser_osmesa riser_options GTest::gtest_main)
  target_compile_definitions(render_tests PRIVATE RISER_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources"
                                                  RISER_BASELINE_CANDIDATES_DIR="${CMAKE_CURRENT_BINARY_DIR}/baseline-candidates"
                                                  RISER_CLI="$<TARGET_FILE:riser>"
                                                  RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  add_dependencies(render_tests riser)
  vtk_module_autoinit(TARGETS render_tests MODULES ${RISER_VTK_LIBRARIES})
  gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render)
endif()

# riserlab's window under Xvfb (xvfb-run starts a server per test run; GLX through Mesa).
if(RISER_BUILD_GUI)
  add_executable(gui_tests test_gui.cpp
    ${PROJECT_SOURCE_DIR}/app/gui/main_window.cpp ${PROJECT_SOURCE_DIR}/app/gui/vtk_view_widget.cpp
    ${PROJECT_SOURCE_DIR}/app/gui/view_thread.cpp
    ${PROJECT_SOURCE_DIR}/app/gui/live_plots.cpp ${PROJECT_SOURCE_DIR}/app/gui/preset_library.cpp
    ${PROJECT_SOURCE_DIR}/app/gui/main_window.hpp ${PROJECT_SOURCE_DIR}/app/gui/vtk_view_widget.hpp
    ${PROJECT_SOURCE_DIR}/app/gui/live_plots.hpp)
  set_target_properties(gui_tests PROPERTIES AUTOMOC ON)
  target_link_libraries(gui_tests PRIVATE riser_render riser_engine riser_options fmt::fmt GTest::gtest
                                          Qt6::Widgets Qt6::Charts Qt6::Test)
  target_compile_definitions(gui_tests PRIVATE RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets"
                                               RISER_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources"
                                               RISER_BASELINE_CANDIDATES_DIR="${CMAKE_CURRENT_BINARY_DIR}/baseline-candidates"
                                               RISERLAB_APP="$<TARGET_FILE:riserlab>")
  add_dependencies(gui_tests riserlab)
  vtk_module_autoinit(TARGETS gui_tests MODULES ${RISER_VTK_LIBRARIES})
  # Under ThreadSanitizer (make test-tsan) the app runs five to fifteen times slower: the
  # refresh-gap test measures the sanitizer, not the app, and is left out there.
  set(riser_gui_filter "")
  if(RISER_SANITIZE_THREAD)
    set(riser_gui_filter "--gtest_filter=-Gui.TheEventLoopKeepsUpWhileTheEngineRunsFlatOut")
  endif()
  add_test(NAME gui_tests COMMAND xvfb-run -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:gui_tests> ${riser_gui_filter})
  # Two xvfb-run -a started at once can pick the same display and one fails to start.
  # Alone, too: Gui.TheEventLoopKeepsUpWhileTheEngineRunsFlatOut measures the window's
  # refresh gaps (6-17 ms beyond the period on this machine), and a second test process
  # on the two cores stretched one to 54 ms, past the 50 ms the app promises, while the
  # GUI waited for nothing of the engine's.
  set_tests_properties(gui_tests PROPERTIES LABELS gui TIMEOUT 300 RESOURCE_LOCK xvfb RUN_SERIAL TRUE)
endif()

# The stress suite (docs/stability.md): label stress, in the default run with few steps;
# `make test-stress` runs it 20 times longer and writes the table in docs/stability.md.
add_executable(stress_tests stress_suite.cpp)
target_link_libraries(stress_tests PRIVATE riser_engine riser_options GTest::gtest_main)
target_compile_definitions(stress_tests PRIVATE RISER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                               RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets")
gtest_discover_tests(stress_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress TIMEOUT 1800)

# The benchmark scripts' arithmetic, against a stand-in benchmark with known counters.
add_test(NAME scaling_ratio_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_scaling_ratio.sh)
set_tests_properties(scaling_ratio_script PROPERTIES LABELS scripts TIMEOUT 60)
add_test(NAME compare_interleaved_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_compare_interleaved.sh)
set_tests_properties(compare_interleaved_script PROPERTIES LABELS scripts TIMEOUT 120)
add_test(NAME cost_by_size_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_cost_by_size.sh)
set_tests_properties(cost_by_size_script PROPERTIES LABELS scripts TIMEOUT 60)
