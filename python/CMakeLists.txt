# The Python module `amesh` (pybind11 from Debian): the package folder build/<preset>/python/amesh
# (use it with PYTHONPATH=build/<preset>/python), installed into Debian's dist-packages.
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
# One binding file per subject (bindings.h declares them); amesh_module.cpp calls them in order.
pybind11_add_module(amesh_python MODULE amesh_module.cpp bindings.cpp bind_errors.cpp bind_mesh.cpp bind_plc.cpp
  bind_files.cpp bind_quality.cpp bind_hull.cpp bind_engines.cpp bind_image.cpp bind_volume.cpp bind_refine.cpp bind_collision.cpp)
set_target_properties(amesh_python PROPERTIES OUTPUT_NAME _amesh LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/amesh)
target_link_libraries(amesh_python PRIVATE amesh_io amesh_engines amesh_image amesh_refine amesh_volume)
amesh_warnings(amesh_python)
amesh_needs_worker(amesh_python)
add_dependencies(amesh_python amesh_oiio)
# The pure-Python part of the package beside the extension.
configure_file(amesh/__init__.py ${CMAKE_BINARY_DIR}/python/amesh/__init__.py COPYONLY)

set(AMESH_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "Where the package amesh is installed (relative to the prefix)")
install(TARGETS amesh_python LIBRARY DESTINATION ${AMESH_PYTHON_INSTALL_DIR}/amesh)
install(FILES amesh/__init__.py DESTINATION ${AMESH_PYTHON_INSTALL_DIR}/amesh)
