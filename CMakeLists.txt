cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK config needs find_package(MPI COMPONENTS C).
project(AdaptiveMeshStudio VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Adaptive mesh generation: image meshing, quality, hull, remeshing")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python module and the image plugin (shared objects).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(AMESH_BUILD_TESTS "Build the QtTest suite" ON)
option(AMESH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(AMESH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(AMESH_FUZZ "Build only the libFuzzer targets of fuzz/ (clang; ASan + UBSan)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AmeshWarnings)

if(AMESH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(MPI COMPONENTS C REQUIRED)
# Every VTK module the project uses, in one call: VTK resolves the modules' own dependencies
# (X11, GLEW, ...) only for the components requested here.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML FiltersVerdict RenderingOpenGL2 RenderingUI
             InteractionStyle RenderingAnnotation RenderingFreeType FiltersGeometry FiltersExtraction FiltersSources
             ImagingCore IOImage IOLegacy)
find_package(CGAL REQUIRED COMPONENTS ImageIO)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
if(AMESH_FUZZ)
  # The readers and their fuzz targets only: no Qt, no programs, no tests.
  add_subdirectory(core)
  add_subdirectory(fuzz)
  return()
endif()
find_package(Qt6 REQUIRED COMPONENTS Core Test Widgets OpenGLWidgets Charts Svg Concurrent)
# Debian's Python, the one its python3-numpy, -meshio, -gmsh and -distributed belong to, even when
# another python3 comes first on PATH (pyenv): the Python module and the Python tests use it.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter)

# The shared third-party data (tests and benchmarks read it from ../shared/data).
set(AMESH_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared third-party test data")

if(AMESH_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(views)
add_subdirectory(app)
add_subdirectory(resources)
# The Python module; not under the sanitizers (Python itself is not instrumented).
if(NOT AMESH_SANITIZE)
  add_subdirectory(python)
endif()

include(AmeshPackaging)
if(AMESH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(AMESH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()
