cmake_minimum_required(VERSION 3.25)
project(RiserLab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(RISER_WERROR "Treat warnings as errors" ON)
option(RISER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RISER_SANITIZE_THREAD "Build with ThreadSanitizer (make test-tsan)" OFF)
option(RISER_BUILD_TESTS "Build the test suite" ON)
option(RISER_BUILD_BENCH "Build the benchmarks" ON)
option(RISER_BUILD_RENDER "Build render/ (VTK) and the headless renderer" ON)
option(RISER_BUILD_GUI "Build riserlab, the Qt 6 desktop app (needs render/)" ON)
option(RISER_FUZZ "Build the libFuzzer targets (clang only; make test-fuzz)" OFF)

# Link-time optimisation in Release builds: the step's hot loops call across files (the
# drag law, the node weights), and inlining them there made the riser's gas_forces stage
# a quarter faster, with the same results bit for bit (docs/performance.md). The sanitizer
# and fuzzer builds (RelWithDebInfo) go without it.
include(CheckIPOSupported)
check_ipo_supported(RESULT riser_ipo_supported LANGUAGES CXX)
if(riser_ipo_supported AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  set(riser_lto ON)
endif()

# Warnings and sanitizers are target options (riser_options), not global flags.
add_library(riser_options INTERFACE)
target_compile_options(riser_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${RISER_WERROR}>:-Werror>)
if(riser_lto)
  # GCC 12 warns falsely about std::string's copies once they are inlined at link time
  # (GCC bug 105651).
  target_link_options(riser_options INTERFACE -Wno-stringop-overflow)
endif()
if(RISER_SANITIZE)
  target_compile_options(riser_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(riser_options INTERFACE -fsanitize=address,undefined)
endif()
if(RISER_SANITIZE_THREAD)
  target_compile_options(riser_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(riser_options INTERFACE -fsanitize=thread)
endif()
if(RISER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RISER_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  target_compile_options(riser_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(riser_options INTERFACE -fsanitize=address,undefined)
endif()

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED)  # the banded pressure-correction solve (engine/banded_spd_solver)

configure_file(engine/version.hpp.in ${CMAKE_BINARY_DIR}/generated/engine/version.hpp @ONLY)

if(RISER_BUILD_RENDER)
  # Debian 12's VTK 9.1 needs C and MPI::MPI_C before find_package(VTK) (issue 5).
  enable_language(C)
  find_package(MPI REQUIRED COMPONENTS C)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonColor FiltersSources FiltersCore ImagingCore IOImage IOXML
    RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
    RenderingContext2D RenderingContextOpenGL2 ChartsCore ViewsContext2D InteractionStyle)
  set(RISER_VTK_LIBRARIES ${VTK_LIBRARIES})
endif()
if(RISER_BUILD_GUI)
  if(NOT RISER_BUILD_RENDER)
    message(FATAL_ERROR "RISER_BUILD_GUI needs RISER_BUILD_RENDER")
  endif()
  find_package(Qt6 REQUIRED COMPONENTS Widgets Charts Test)
endif()

add_subdirectory(engine)
if(RISER_BUILD_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(app)

if(RISER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(RISER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(RISER_FUZZ)
  add_subdirectory(fuzz)
endif()
