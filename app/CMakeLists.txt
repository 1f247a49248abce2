# Thin executables over the libraries: `riser` (headless CLI) and, later, `riserlab` (GUI).
add_executable(riser riser_main.cpp progress.cpp run_setup.cpp)
target_link_libraries(riser PRIVATE riser_engine riser_options CLI11::CLI11 fmt::fmt)
if(RISER_BUILD_RENDER)
  # The headless renderer: `riser render` and `riser plot`, drawn through OSMesa.
  target_sources(riser PRIVATE render_command.cpp plot_command.cpp paraview_output.cpp)
  target_compile_definitions(riser PRIVATE RISER_WITH_RENDER=1)
  target_link_libraries(riser PRIVATE riser_render riser_osmesa nlohmann_json::nlohmann_json)
  vtk_module_autoinit(TARGETS riser MODULES ${RISER_VTK_LIBRARIES})
endif()
