# core/io: readers and writers. VTK is used for .vtu (and the Mesh <-> vtkUnstructuredGrid
# conversion); every other format has its own reader here. Images go through OpenImageIO, in a plugin.
add_library(amesh_io STATIC
  text_reader.cpp output_file.cpp mesh_io.cpp format_vtk_legacy.cpp format_msh.cpp format_msh_write.cpp format_tetgen.cpp format_medit.cpp
  format_surface.cpp format_ply.cpp image_io.cpp vtu_client.cpp plugin_loader.cpp volume_io.cpp volume_common.cpp
  volume_inr.cpp volume_nifti.cpp volume_metaimage.cpp volume_nrrd.cpp volume_slices.cpp)
# zlib: gzip-compressed 3D images (.inr.gz, .nii.gz) and compressed MetaImage / NRRD data.
find_package(ZLIB REQUIRED)
target_link_libraries(amesh_io PUBLIC amesh_core PRIVATE ${CMAKE_DL_LIBS} ZLIB::ZLIB)
amesh_warnings(amesh_io)

# VTK: the Mesh <-> vtkUnstructuredGrid conversion (views, tests, benchmarks) and VTK's XML I/O,
# which the programs reach through the plugin libamesh_vtu.so (vtu_plugin.h), opened on the first
# .vtu file: build/<preset>/lib/amesh/libamesh_vtu.so, installed as <prefix>/lib/amesh/.
add_library(amesh_vtk STATIC vtk_grid.cpp format_vtu.cpp)
target_link_libraries(amesh_vtk PUBLIC amesh_io VTK::CommonCore VTK::CommonDataModel PRIVATE VTK::IOXML)
amesh_warnings(amesh_vtk)
add_library(amesh_vtu MODULE vtu_plugin.cpp)
target_link_libraries(amesh_vtu PRIVATE amesh_vtk)
set_target_properties(amesh_vtu PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/amesh CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
target_link_options(amesh_vtu PRIVATE -Wl,--exclude-libs,ALL)
amesh_warnings(amesh_vtu)
install(TARGETS amesh_vtu LIBRARY DESTINATION lib/amesh)
# What reads or writes .vtu files needs the plugin built (a dependency of the programs, not of
# amesh_io: the plugin links amesh_io itself).
function(amesh_needs_plugins target)
  add_dependencies(${target} amesh_vtu amesh_oiio)
endfunction()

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
