# core/volume: 3D images to tetrahedral meshes (volume.h, the voxel array, is part of amesh_core).
# The methods go through the engine interface (cgal3d's image meshing runs in the worker); reading
# the files is core/io's (volume_io.h).
add_library(amesh_volume STATIC volume_mesher.cpp interface_distance.cpp voxel_raster.cpp thesis_method.cpp conforming_method.cpp)
target_link_libraries(amesh_volume PUBLIC amesh_core amesh_engines amesh_refine)
amesh_warnings(amesh_volume)
