# core/io: readers and writers. VTK is used for .vtu (and the Mesh <-> vtkUnstructuredGrid
# conversion); every other format has its own reader here. Images go through OpenImageIO, in a plugin.
add_library(amesh_io STATIC
  text_reader.cpp mesh_io.cpp vtk_grid.cpp format_vtu.cpp format_vtk_legacy.cpp format_msh.cpp
  format_tetgen.cpp format_medit.cpp format_surface.cpp format_ply.cpp image_io.cpp)
target_link_libraries(amesh_io PUBLIC amesh_core VTK::CommonCore VTK::CommonDataModel PRIVATE VTK::IOXML ${CMAKE_DL_LIBS})
amesh_warnings(amesh_io)

# OpenImageIO in a plugin opened on first use (core/io/image_plugin.h): built next to the programs
# as build/<preset>/lib/amesh/libamesh_oiio.so, installed as <prefix>/lib/amesh/libamesh_oiio.so.
add_library(amesh_oiio MODULE image_plugin_oiio.cpp)
target_include_directories(amesh_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(amesh_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(amesh_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/amesh CXX_VISIBILITY_PRESET hidden)
amesh_warnings(amesh_oiio)
install(TARGETS amesh_oiio LIBRARY DESTINATION lib/amesh)
target_compile_definitions(amesh_io PRIVATE AMESH_PLUGIN_BUILD_DIR="${CMAKE_BINARY_DIR}/lib/amesh"
                                            AMESH_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/lib/amesh")
# Everything that reads or writes images needs the plugin built.
add_dependencies(amesh_io amesh_oiio)
