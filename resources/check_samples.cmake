# Regenerates the shipped samples with amesh and compares them byte for byte.
# The commands here are the ones that made resources/samples/.
function(check_sample name)
  execute_process(COMMAND ${AMESH} ${ARGN} -o ${OUT}/${name} RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "amesh ${ARGN} failed (${rc})")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${SAMPLES}/${name} ${OUT}/${name} RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "resources/samples/${name} is not what 'amesh ${ARGN}' generates")
  endif()
  message(STATUS "${name}: identical to 'amesh ${ARGN}'")
endfunction()

check_sample(box-bad-cells.mesh generate box --n 6 --bad-fraction 0.15)
check_sample(square-bad-cells.msh generate square --n 12)
check_sample(shapes.png generate picture)
