# core/io: readers and writers. VTK is used for .vtu (and the Mesh <-> vtkUnstructuredGrid
# conversion); every other format has its own reader here. Images go through OpenImageIO.
add_library(amesh_io STATIC
  text_reader.cpp mesh_io.cpp vtk_grid.cpp format_vtu.cpp format_vtk_legacy.cpp format_msh.cpp
  format_tetgen.cpp format_medit.cpp format_surface.cpp format_ply.cpp image_io.cpp)
target_link_libraries(amesh_io PUBLIC amesh_core VTK::CommonCore VTK::CommonDataModel PRIVATE VTK::IOXML PkgConfig::OIIO)
amesh_warnings(amesh_io)
