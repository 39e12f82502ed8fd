# resources/: samples the project generates itself (amesh generate), never third-party files.
# The test below regenerates each sample and checks that the shipped file is exactly that output.
if(AMESH_BUILD_TESTS)
  set(samples_dir ${CMAKE_CURRENT_SOURCE_DIR}/samples)
  add_test(NAME samples_are_generated
           COMMAND ${CMAKE_COMMAND} -DAMESH=$<TARGET_FILE:amesh> -DSAMPLES=${samples_dir}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_samples.cmake)
endif()
