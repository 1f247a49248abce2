# libFuzzer targets for scene files, `--set` overrides and checkpoints (make test-fuzz). Only with clang:
# configure with CC=clang CXX=clang++ -DRISER_FUZZ=ON; the engine is then built with
# -fsanitize=fuzzer-no-link,address,undefined (see the top-level CMakeLists.txt).
foreach(target fuzz_scene fuzz_overrides fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE riser_engine riser_options)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_overrides PRIVATE RISER_FUZZ_BASE_SCENE="${PROJECT_SOURCE_DIR}/tests/data/mini-riser.toml")
