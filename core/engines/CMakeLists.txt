# core/engines: mesher engines behind one interface (mesher.h). CGAL and TetGen types stay in the
# engine files.
find_library(AMESH_TETGEN NAMES tet REQUIRED)
add_library(amesh_engines STATIC registry.cpp isolated.cpp cgal2d_engine.cpp tetgen_engine.cpp cgal3d_engine.cpp remesh.cpp versions.cpp self_intersections.cpp)
target_link_libraries(amesh_engines PUBLIC amesh_core PRIVATE CGAL::CGAL ${AMESH_TETGEN})
amesh_warnings(amesh_engines)
target_compile_definitions(amesh_engines PRIVATE AMESH_VERSION="${PROJECT_VERSION}")
