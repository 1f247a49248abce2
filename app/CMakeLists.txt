# Thin executables over the libraries: `riser` (headless CLI) and, later, `riserlab` (GUI).
add_executable(riser riser_main.cpp progress.cpp run_setup.cpp bench_command.cpp summary_command.cpp)
target_link_libraries(riser PRIVATE riser_engine riser_options CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# `riser bench` reads the presets of this source tree.
target_compile_definitions(riser PRIVATE RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets")
if(RISER_BUILD_RENDER)
  # The headless renderer: `riser render` and `riser plot`, drawn through OSMesa.
  target_sources(riser PRIVATE render_command.cpp plot_command.cpp paraview_output.cpp)
  target_compile_definitions(riser PRIVATE RISER_WITH_RENDER=1)
  target_link_libraries(riser PRIVATE riser_render riser_osmesa nlohmann_json::nlohmann_json)
  vtk_module_autoinit(TARGETS riser MODULES ${RISER_VTK_LIBRARIES})
endif()

# riserlab: the Qt 6 desktop app. Never linked with riser_osmesa (its GLX shim would break
# GLX), and not with VTK's Qt 5 GUISupportQt (app/gui/vtk_view_widget.hpp).
if(RISER_BUILD_GUI)
  add_executable(riserlab
    gui/riserlab_main.cpp gui/main_window.cpp gui/vtk_view_widget.cpp gui/view_thread.cpp gui/live_plots.cpp gui/preset_library.cpp)
  set_target_properties(riserlab PROPERTIES AUTOMOC ON)
  target_link_libraries(riserlab PRIVATE riser_render riser_engine riser_options CLI11::CLI11 fmt::fmt
                                         Qt6::Widgets Qt6::Charts)
  target_compile_definitions(riserlab PRIVATE RISER_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets")
  vtk_module_autoinit(TARGETS riserlab MODULES ${RISER_VTK_LIBRARIES})
endif()
