# libFuzzer targets for scene files and checkpoints (make test-fuzz). Only with clang:
# configure with CC=clang CXX=clang++ -DRISER_FUZZ=ON; the engine is then built with
# -fsanitize=fuzzer-no-link,address,undefined (see the top-level CMakeLists.txt).
foreach(target fuzz_scene fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE riser_engine riser_options)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
