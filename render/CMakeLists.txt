# render/: the VTK scene of particles and gas fields, pictures, plots and ParaView files.
# Depends on engine/ and VTK, never on Qt.
add_library(riser_render STATIC
  charts.cpp
  color_maps.cpp
  csv_table.cpp
  image_io.cpp
  movie.cpp
  paraview_export.cpp
  quantities.cpp
  riser_view.cpp
)
target_link_libraries(riser_render
  PUBLIC riser_engine ${RISER_VTK_LIBRARIES}
  PRIVATE riser_options fmt::fmt)

# Headless OpenGL through OSMesa: only for executables without a display (riser, tests).
# An object library, so that glx_shim.cpp's definitions always reach the executable; libOSMesa
# is linked as a needed library so that VTK's direct GL 1.1 calls bind to it.
add_library(riser_osmesa OBJECT osmesa_window.cpp glx_shim.cpp frame_pipeline.cpp)
target_link_libraries(riser_osmesa PUBLIC riser_render ${RISER_VTK_LIBRARIES} "-Wl,--no-as-needed" OSMesa "-Wl,--as-needed" dl
                                   PRIVATE riser_options)
target_include_directories(riser_osmesa PUBLIC ${PROJECT_SOURCE_DIR})

# VTK's object factories (the OpenGL2 renderers, FreeType text) register from the sources
# that include VTK headers, so the libraries themselves need the autoinit definitions.
vtk_module_autoinit(TARGETS riser_render riser_osmesa MODULES ${RISER_VTK_LIBRARIES})
