# QtTest suite, run by ctest. Tests that read ../shared/data skip when it is absent.
set(CMAKE_AUTOMOC ON)

function(amesh_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE amesh_io Qt6::Test)
  target_compile_definitions(${name} PRIVATE AMESH_SHARED_DATA="${AMESH_SHARED_DATA}"
                             AMESH_BINARY="$<TARGET_FILE:amesh>" AMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  amesh_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

amesh_test(test_geometry)
amesh_test(test_quality)
target_link_libraries(test_quality PRIVATE VTK::FiltersVerdict)
amesh_test(test_classify)
amesh_test(test_topology)
amesh_test(test_io_roundtrip)
amesh_test(test_io_malformed)
amesh_test(test_cli)
add_dependencies(test_cli amesh)
amesh_test(test_engines)
target_link_libraries(test_engines PRIVATE amesh_engines)
amesh_test(test_image)
target_link_libraries(test_image PRIVATE amesh_image)
amesh_test(test_studio)
target_link_libraries(test_studio PRIVATE amesh_app)
add_dependencies(test_studio amesh)
set_tests_properties(test_studio PROPERTIES TIMEOUT 600)
amesh_test(test_rendering)
target_link_libraries(test_rendering PRIVATE amesh_views)
# The OpenGL driver (Mesa) and the X libraries loaded by Qt and VTK leak at exit in frames that
# LeakSanitizer cannot attribute (unloaded modules); the GUI and rendering tests therefore run
# without leak detection under the asan preset. Every other sanitizer check stays on.
if(AMESH_SANITIZE)
  set_tests_properties(test_studio test_rendering PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
