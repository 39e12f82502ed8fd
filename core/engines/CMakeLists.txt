# core/engines: mesher engines behind one interface (mesher.h). CGAL and TetGen types stay in the
# engine files.
find_library(AMESH_TETGEN NAMES tet REQUIRED)
add_library(amesh_engines STATIC registry.cpp worker_process.cpp worker_protocol.cpp worker_side.cpp cgal2d_engine.cpp tetgen_engine.cpp cgal3d_engine.cpp cgal_image_engine.cpp remesh.cpp versions.cpp self_intersections.cpp)
target_link_libraries(amesh_engines PUBLIC amesh_core PRIVATE CGAL::CGAL CGAL::CGAL_ImageIO ${AMESH_TETGEN})
amesh_warnings(amesh_engines)
target_compile_definitions(amesh_engines PRIVATE AMESH_VERSION="${PROJECT_VERSION}")

# The worker program the engines run in (worker_process.h): build/<preset>/lib/amesh/amesh-worker,
# installed as <prefix>/lib/amesh/amesh-worker.
add_executable(amesh-worker worker_main.cpp)
target_link_libraries(amesh-worker PRIVATE amesh_engines)
set_target_properties(amesh-worker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/amesh)
amesh_warnings(amesh-worker)
install(TARGETS amesh-worker RUNTIME DESTINATION lib/amesh)
target_compile_definitions(amesh_engines PRIVATE AMESH_WORKER_BUILD_PATH="${CMAKE_BINARY_DIR}/lib/amesh/amesh-worker"
                                                 AMESH_WORKER_INSTALL_PATH="${CMAKE_INSTALL_PREFIX}/lib/amesh/amesh-worker")
# Whatever links the engines needs the worker built (a dependency, not a link: the worker links
# the engines itself).
function(amesh_needs_worker target)
  add_dependencies(${target} amesh-worker)
  amesh_needs_plugins(${target})
endfunction()
