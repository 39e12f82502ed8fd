# core/refine: quality refinement (DOMAIN.md section 8). Local improvement needs only the core;
# the thesis' strategy remeshes through the engine interface.
add_library(amesh_refine STATIC refine.cpp target_rules.cpp engine_steps.cpp refine_report.cpp improve.cpp transfer.cpp)
target_link_libraries(amesh_refine PUBLIC amesh_core amesh_engines)
amesh_warnings(amesh_refine)
target_compile_options(amesh_refine PRIVATE -fno-math-errno -fno-trapping-math)
