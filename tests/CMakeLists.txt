# QtTest suite, run by ctest. Tests that read ../shared/data skip when it is absent.
find_package(Qt6 REQUIRED COMPONENTS Test)
find_package(VTK REQUIRED COMPONENTS FiltersVerdict)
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
