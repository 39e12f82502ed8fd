# QtTest suite, run by ctest. Tests that read ../shared/data skip when it is absent.
set(CMAKE_AUTOMOC ON)

# amesh_test(NAME [CORE_ONLY] [LABELS ...]): CORE_ONLY tests never run an engine or read a file
# through a plugin, so they do not wait for the worker and the plugins to be built.
# Labels: fast (core tests of a second or two: ctest -L fast), gui (need a display), slow (the rest).
function(amesh_test name)
  cmake_parse_arguments(T "CORE_ONLY" "" "LABELS" ${ARGN})
  add_executable(${name} ${name}.cpp ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE amesh_io Qt6::Test)
  target_compile_definitions(${name} PRIVATE AMESH_SHARED_DATA="${AMESH_SHARED_DATA}"
                             AMESH_BINARY="$<TARGET_FILE:amesh>" AMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  amesh_warnings(${name})
  if(NOT T_CORE_ONLY)
    amesh_needs_worker(${name})
  endif()
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_LABELS)
    set(T_LABELS slow)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

amesh_test(test_geometry CORE_ONLY LABELS fast)
amesh_test(test_quality CORE_ONLY LABELS fast)
target_link_libraries(test_quality PRIVATE amesh_vtk VTK::FiltersVerdict)
amesh_test(test_classify CORE_ONLY LABELS fast)
amesh_test(test_topology CORE_ONLY LABELS fast)
amesh_test(test_io_roundtrip LABELS fast)
target_link_libraries(test_io_roundtrip PRIVATE amesh_vtk VTK::IOLegacy VTK::IOXML)
amesh_test(test_io_malformed LABELS fast)
amesh_test(test_io_vtu LABELS fast)
target_link_libraries(test_io_vtu PRIVATE amesh_vtk VTK::IOXML)
amesh_test(test_cli)
target_link_libraries(test_cli PRIVATE amesh_refine amesh_image)
add_dependencies(test_cli amesh)
amesh_test(test_cli_meshing)
target_link_libraries(test_cli_meshing PRIVATE amesh_refine amesh_image)
add_dependencies(test_cli_meshing amesh)
amesh_test(test_outputs)
add_dependencies(test_outputs amesh)
amesh_test(test_engines)
target_link_libraries(test_engines PRIVATE amesh_engines amesh_refine)
amesh_test(test_engine_guards)
target_link_libraries(test_engine_guards PRIVATE amesh_engines)
add_dependencies(test_engine_guards amesh)
amesh_test(test_collision)
target_link_libraries(test_collision PRIVATE amesh_engines)
amesh_test(test_refine)
target_link_libraries(test_refine PRIVATE amesh_refine)
amesh_test(test_image)
target_link_libraries(test_image PRIVATE amesh_image)
add_dependencies(test_image amesh)
amesh_test(test_refine_session CORE_ONLY LABELS fast)
target_link_libraries(test_refine_session PRIVATE amesh_app)
amesh_test(test_studio LABELS gui)
target_link_libraries(test_studio PRIVATE amesh_app)
add_dependencies(test_studio amesh)
# RUN_SERIAL: saved_screenshot_equals_the_screen grabs its window from the screen, which the other
# GUI tests' windows on the same virtual X server must not cover.
set_tests_properties(test_studio PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
amesh_test(test_studio_flow LABELS gui)
target_link_libraries(test_studio_flow PRIVATE amesh_app)
target_compile_definitions(test_studio_flow PRIVATE AMESH_STUDIO_BINARY="$<TARGET_FILE:amesh-studio>")
add_dependencies(test_studio_flow amesh amesh-studio)
set_tests_properties(test_studio_flow PROPERTIES TIMEOUT 600)
amesh_test(test_panels LABELS gui)
target_link_libraries(test_panels PRIVATE amesh_app)
add_dependencies(test_panels amesh)
set_tests_properties(test_panels PROPERTIES TIMEOUT 600)
amesh_test(test_rendering LABELS gui)
target_link_libraries(test_rendering PRIVATE amesh_views)
# Interoperability with real third-party readers and writers: meshio and Gmsh (Python unittest).
add_test(NAME test_interop COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interop/test_interop.py)
set_tests_properties(test_interop PROPERTIES LABELS slow ENVIRONMENT "AMESH=$<TARGET_FILE:amesh>")
# The Python module (not built under the sanitizers).
if(TARGET amesh_python)
  add_test(NAME test_python COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_python.py)
  set_tests_properties(test_python PROPERTIES LABELS slow ENVIRONMENT
    "AMESH=$<TARGET_FILE:amesh>;PYTHONPATH=${CMAKE_BINARY_DIR}/python;AMESH_SHARED_DATA=${AMESH_SHARED_DATA}")
  # The Dask batch example on a LocalCluster (python3-distributed).
  add_test(NAME test_dask COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_dask.py)
  set_tests_properties(test_dask PROPERTIES LABELS slow TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;AMESH_SHARED_DATA=${AMESH_SHARED_DATA};AMESH_BATCH_EXAMPLE=${PROJECT_SOURCE_DIR}/python/examples/batch.py")
endif()
# The Debian package: built, checked by lintian, installed, used and removed (root only; not
# under the sanitizers). RUN_SERIAL: it changes the machine's /usr.
if(NOT AMESH_SANITIZE)
  add_test(NAME test_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(test_package PROPERTIES LABELS slow RUN_SERIAL TRUE TIMEOUT 900)
endif()
# The OpenGL driver (Mesa) and the X libraries loaded by Qt and VTK leak at exit in frames that
# LeakSanitizer cannot attribute (unloaded modules); the GUI and rendering tests therefore run
# without leak detection under the asan preset. Every other sanitizer check stays on.
if(AMESH_SANITIZE)
  set_tests_properties(test_studio test_studio_flow test_panels test_rendering PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
amesh_test(test_image_error)
target_link_libraries(test_image_error PRIVATE amesh_image)
