# QtTest suite, run by ctest. Tests that read ../shared/data skip when it is absent.
set(CMAKE_AUTOMOC ON)

function(amesh_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE amesh_io Qt6::Test)
  target_compile_definitions(${name} PRIVATE AMESH_SHARED_DATA="${AMESH_SHARED_DATA}"
                             AMESH_BINARY="$<TARGET_FILE:amesh>" AMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  amesh_warnings(${name})
  amesh_needs_worker(${name})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

amesh_test(test_geometry)
amesh_test(test_quality)
target_link_libraries(test_quality PRIVATE amesh_vtk VTK::FiltersVerdict)
amesh_test(test_classify)
amesh_test(test_topology)
amesh_test(test_io_roundtrip)
target_link_libraries(test_io_roundtrip PRIVATE amesh_vtk VTK::IOLegacy VTK::IOXML)
amesh_test(test_io_malformed)
amesh_test(test_cli)
target_link_libraries(test_cli PRIVATE amesh_refine amesh_image)
add_dependencies(test_cli amesh)
amesh_test(test_engines)
target_link_libraries(test_engines PRIVATE amesh_engines)
amesh_test(test_collision)
target_link_libraries(test_collision PRIVATE amesh_engines)
amesh_test(test_refine)
target_link_libraries(test_refine PRIVATE amesh_refine)
amesh_test(test_image)
target_link_libraries(test_image PRIVATE amesh_image)
amesh_test(test_studio)
target_link_libraries(test_studio PRIVATE amesh_app)
add_dependencies(test_studio amesh)
set_tests_properties(test_studio PROPERTIES TIMEOUT 600)
amesh_test(test_studio_flow)
target_link_libraries(test_studio_flow PRIVATE amesh_app)
target_compile_definitions(test_studio_flow PRIVATE AMESH_STUDIO_BINARY="$<TARGET_FILE:amesh-studio>")
add_dependencies(test_studio_flow amesh amesh-studio)
set_tests_properties(test_studio_flow PROPERTIES TIMEOUT 600)
amesh_test(test_rendering)
target_link_libraries(test_rendering PRIVATE amesh_views)
# Interoperability with real third-party readers and writers: meshio and Gmsh (Python unittest).
add_test(NAME test_interop COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interop/test_interop.py)
set_tests_properties(test_interop PROPERTIES ENVIRONMENT "AMESH=$<TARGET_FILE:amesh>")
# The Python module (not built under the sanitizers).
if(TARGET amesh_python)
  add_test(NAME test_python COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_python.py)
  set_tests_properties(test_python PROPERTIES ENVIRONMENT
    "AMESH=$<TARGET_FILE:amesh>;PYTHONPATH=${CMAKE_BINARY_DIR}/python;AMESH_SHARED_DATA=${AMESH_SHARED_DATA}")
  # The Dask batch example on a LocalCluster (python3-distributed).
  add_test(NAME test_dask COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_dask.py)
  set_tests_properties(test_dask PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;AMESH_SHARED_DATA=${AMESH_SHARED_DATA};AMESH_BATCH_EXAMPLE=${PROJECT_SOURCE_DIR}/python/examples/batch.py")
endif()
# The Debian package: built, checked by lintian, installed, used and removed (root only; not
# under the sanitizers). RUN_SERIAL: it changes the machine's /usr.
if(NOT AMESH_SANITIZE)
  add_test(NAME test_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(test_package PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)
endif()
# The OpenGL driver (Mesa) and the X libraries loaded by Qt and VTK leak at exit in frames that
# LeakSanitizer cannot attribute (unloaded modules); the GUI and rendering tests therefore run
# without leak detection under the asan preset. Every other sanitizer check stays on.
if(AMESH_SANITIZE)
  set_tests_properties(test_studio test_studio_flow test_rendering PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
amesh_test(test_image_error)
target_link_libraries(test_image_error PRIVATE amesh_image)
