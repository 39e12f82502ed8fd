# libFuzzer targets (the fuzz preset: clang, libFuzzer + ASan + UBSan): one per reader and one for
# the image-meshing pipeline. Built with
# `cmake --build --preset fuzz --target fuzzers`; packaging/fuzz.sh makes the seed corpora and runs
# them.
set(AMESH_FUZZ_READERS vtu vtk msh mesh off obj stl ply poly node png inr nii mha nrrd)
add_custom_target(fuzzers)
foreach(ext IN LISTS AMESH_FUZZ_READERS)
  add_executable(fuzz_${ext} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${ext} PRIVATE AMESH_FUZZ_EXTENSION="${ext}")
  target_link_libraries(fuzz_${ext} PRIVATE amesh_io)
  amesh_needs_plugins(fuzz_${ext})
  target_link_options(fuzz_${ext} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${ext})
endforeach()

# The image-meshing pipeline on small decoded images (fuzz_image_mesh.cpp).
add_executable(fuzz_image_mesh fuzz_image_mesh.cpp)
target_link_libraries(fuzz_image_mesh PRIVATE amesh_image)
target_link_options(fuzz_image_mesh PRIVATE -fsanitize=fuzzer)
add_dependencies(fuzzers fuzz_image_mesh)
