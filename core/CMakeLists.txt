# core: the mesh model and its algorithms. No Qt or VTK; CGAL only inside geometry.cpp.
add_library(amesh_core STATIC
  errors.cpp mesh.cpp geometry.cpp quality.cpp classify.cpp evaluation.cpp topology.cpp hull.cpp sample.cpp)
target_include_directories(amesh_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(amesh_core PUBLIC Threads::Threads PRIVATE CGAL::CGAL)
amesh_warnings(amesh_core)

add_subdirectory(io)
