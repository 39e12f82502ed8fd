# core: the mesh model and its algorithms. No Qt or VTK; CGAL only inside predicates.cpp (the
# exact fallback of the orientation predicates that geometry, collision and refinement share).
# CGAL's target adds -frounding-math to every file that links it, which stops the vectoriser:
# predicates.cpp is therefore compiled on its own.
add_library(amesh_predicates OBJECT predicates.cpp)
target_include_directories(amesh_predicates PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(amesh_predicates PRIVATE CGAL::CGAL)
amesh_warnings(amesh_predicates)

add_library(amesh_core STATIC
  errors.cpp numbers.cpp progress.cpp fast_math.cpp geometry.cpp measures.cpp report_tree.cpp mesh.cpp plc.cpp quality.cpp classify.cpp evaluation.cpp topology.cpp hull.cpp sample_meshes.cpp image/image.cpp volume/volume.cpp
  collision/cell_tree.cpp collision/overlap.cpp collision/collider.cpp collision/results.cpp
  $<TARGET_OBJECTS:amesh_predicates>)
target_include_directories(amesh_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(amesh_core PUBLIC Threads::Threads $<LINK_ONLY:CGAL::CGAL>)
# glibc's vector math library (acos pairs in core/fast_math.h), where it exists.
find_library(AMESH_LIBMVEC NAMES mvec libmvec.so.1)
if(AMESH_LIBMVEC)
  target_link_libraries(amesh_core PRIVATE ${AMESH_LIBMVEC})
  target_compile_definitions(amesh_core PRIVATE AMESH_HAVE_LIBMVEC)
endif()
amesh_warnings(amesh_core)
# The kernels never read errno or floating-point exception flags: without them, sqrt is one
# instruction and the branch-free selects of the batch kernels vectorise.
target_compile_options(amesh_core PRIVATE -fno-math-errno -fno-trapping-math)

# Linked into the executables only (see the file); the sanitizers interpose malloc themselves.
add_library(amesh_huge_pages OBJECT huge_pages.cpp)
amesh_warnings(amesh_huge_pages)
function(amesh_use_huge_pages target)
  if(NOT AMESH_SANITIZE AND NOT AMESH_FUZZ AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:amesh_huge_pages>)
  endif()
endfunction()

add_subdirectory(io)
add_subdirectory(engines)
add_subdirectory(image)
add_subdirectory(volume)
add_subdirectory(refine)
