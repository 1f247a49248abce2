# Thin executables over the libraries: `riser` (headless CLI) now, `riserlab` (GUI) later.
add_executable(riser riser_main.cpp progress.cpp)
target_link_libraries(riser PRIVATE riser_engine riser_options CLI11::CLI11 fmt::fmt)
