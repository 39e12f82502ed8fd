# cli: the amesh command (thin: parse, call core/io/engines, print).
add_library(amesh_cli_commands STATIC args.cpp report.cpp progress_line.cpp commands.cpp mesh_commands.cpp image_commands.cpp collide_command.cpp refine_command.cpp volume_commands.cpp compare_command.cpp)
target_link_libraries(amesh_cli_commands PUBLIC amesh_io amesh_engines amesh_image amesh_refine amesh_volume)
amesh_warnings(amesh_cli_commands)

add_executable(amesh main.cpp)
target_link_libraries(amesh PRIVATE amesh_cli_commands)
amesh_use_huge_pages(amesh)
amesh_needs_worker(amesh)
amesh_warnings(amesh)

# The manual page, made by amesh from its own help texts after every build.
add_custom_command(TARGET amesh POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/man/man1
                   COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0 $<TARGET_FILE:amesh> --manpage ${CMAKE_BINARY_DIR}/share/man/man1/amesh.1
                   VERBATIM)
install(TARGETS amesh RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/desktop/amesh.bash-completion DESTINATION share/bash-completion/completions RENAME amesh)
