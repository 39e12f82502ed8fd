# core/engines: mesher engines behind one interface (mesher.h). CGAL and TetGen types stay in the
# engine files.
find_library(AMESH_TETGEN NAMES tet REQUIRED)
add_library(amesh_engines STATIC registry.cpp worker_process.cpp worker_protocol.cpp worker_side.cpp cgal2d_engine.cpp tetgen_engine.cpp cgal3d_engine.cpp cgal_image_engine.cpp remesh.cpp versions.cpp self_intersections.cpp plugin_engines.cpp surface_pieces.cpp compare.cpp)
target_link_libraries(amesh_engines PUBLIC amesh_core PRIVATE amesh_io CGAL::CGAL CGAL::CGAL_ImageIO ${AMESH_TETGEN})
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

# Engines netgen and gmsh: their libraries (each with OpenCASCADE, MPI and about ninety shared
# libraries) in plugins that only the worker opens (engine_plugin.h), next to the other plugins
# in build/<preset>/lib/amesh, installed in <prefix>/lib/amesh.
find_library(AMESH_NGLIB NAMES nglib PATHS /usr/lib/x86_64-linux-gnu/netgen REQUIRED)
find_path(AMESH_NGLIB_INCLUDE nglib.h PATH_SUFFIXES netgen REQUIRED)
add_library(amesh_netgen MODULE netgen_plugin.cpp)
target_include_directories(amesh_netgen PRIVATE ${AMESH_NGLIB_INCLUDE})
target_link_libraries(amesh_netgen PRIVATE amesh_core ${AMESH_NGLIB})
find_library(AMESH_GMSH NAMES gmsh REQUIRED)
find_path(AMESH_GMSH_INCLUDE gmsh.h REQUIRED)
add_library(amesh_gmsh MODULE gmsh_plugin.cpp)
target_include_directories(amesh_gmsh PRIVATE ${AMESH_GMSH_INCLUDE})
target_link_libraries(amesh_gmsh PRIVATE amesh_core ${AMESH_GMSH})
foreach(plugin amesh_netgen amesh_gmsh)
  set_target_properties(${plugin} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/amesh CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${plugin} PRIVATE -Wl,--exclude-libs,ALL)
  amesh_warnings(${plugin})
  install(TARGETS ${plugin} LIBRARY DESTINATION lib/amesh)
endforeach()
# nglib lives outside the loader's path (/usr/lib/<arch>/netgen) and a run path in a Debian
# package is a lintian error: the worker opens nglib by its full path before the plugin, whose
# need of it is then met (plugin_engines.cpp).
target_compile_definitions(amesh_engines PRIVATE AMESH_NGLIB_LIBRARY="${AMESH_NGLIB}")
add_dependencies(amesh-worker amesh_netgen amesh_gmsh)
