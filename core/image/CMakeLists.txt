# core/image: image meshing (image.h, the pixel array, is part of amesh_core) (DOMAIN.md section 7). Uses the engine interface for remeshing; image
# decoding is in core/io (OpenImageIO), so this library works on plain pixel arrays.
add_library(amesh_image STATIC image_mesher.cpp image_report.cpp pixel_domain.cpp importance.cpp engine_input.cpp remesh_and_colour.cpp error_driven.cpp quality_insertion.cpp quality_polish.cpp colour_fit.cpp render.cpp render_scene.cpp)
target_link_libraries(amesh_image PUBLIC amesh_core amesh_engines PRIVATE CGAL::CGAL)
amesh_warnings(amesh_image)
target_compile_options(amesh_image PRIVATE -fno-math-errno -fno-trapping-math)
