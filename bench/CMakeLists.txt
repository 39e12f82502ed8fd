# Benchmarks (Google Benchmark), each compared side by side with a peer in the same run.
add_executable(bench_quality bench_quality.cpp)
amesh_needs_worker(bench_quality)
target_link_libraries(bench_quality PRIVATE amesh_vtk benchmark::benchmark VTK::FiltersVerdict)
amesh_warnings(bench_quality)

add_executable(bench_engines bench_engines.cpp)
amesh_needs_worker(bench_engines)
target_link_libraries(bench_engines PRIVATE amesh_engines amesh_io benchmark::benchmark CGAL::CGAL ${AMESH_TETGEN})
amesh_warnings(bench_engines)

# The netgen engine against nglib itself (linked here directly; the engine's plugin opens it in
# the worker).
add_executable(bench_netgen bench_netgen.cpp)
amesh_needs_worker(bench_netgen)
target_include_directories(bench_netgen PRIVATE ${AMESH_NGLIB_INCLUDE})
target_link_libraries(bench_netgen PRIVATE amesh_engines amesh_io benchmark::benchmark ${AMESH_NGLIB})
target_compile_definitions(bench_netgen PRIVATE AMESH_SHARED_DATA="${AMESH_SHARED_DATA}")
get_filename_component(AMESH_NGLIB_DIR ${AMESH_NGLIB} DIRECTORY)
set_target_properties(bench_netgen PROPERTIES BUILD_RPATH ${AMESH_NGLIB_DIR})
amesh_warnings(bench_netgen)

add_executable(bench_image bench_image.cpp)
amesh_needs_worker(bench_image)
target_link_libraries(bench_image PRIVATE amesh_image amesh_io benchmark::benchmark CGAL::CGAL)
target_compile_definitions(bench_image PRIVATE AMESH_SHARED_DATA="${AMESH_SHARED_DATA}")
amesh_warnings(bench_image)

add_executable(bench_collision bench_collision.cpp)
amesh_needs_worker(bench_collision)
target_link_libraries(bench_collision PRIVATE amesh_vtk benchmark::benchmark)
amesh_warnings(bench_collision)

# The studio driven under Xvfb (no Google Benchmark: it runs the Qt event loop).
add_executable(bench_studio bench_studio.cpp)
amesh_needs_worker(bench_studio)
target_link_libraries(bench_studio PRIVATE amesh_app)
amesh_use_huge_pages(bench_studio)
set_target_properties(bench_studio PROPERTIES AUTOMOC ON)
amesh_warnings(bench_studio)

# Quality refinement against the tetgen program (plain program: it prints the table in docs/performance.md).
add_executable(bench_refine bench_refine.cpp)
amesh_needs_worker(bench_refine)
target_link_libraries(bench_refine PRIVATE amesh_refine amesh_image amesh_io)
amesh_warnings(bench_refine)

# Both image meshing strategies and the greedy anchor (plain program: it prints the table in docs/performance.md).
add_executable(bench_image_strategies bench_image_strategies.cpp)
amesh_needs_worker(bench_image_strategies)
target_link_libraries(bench_image_strategies PRIVATE amesh_image amesh_io)
amesh_warnings(bench_image_strategies)
