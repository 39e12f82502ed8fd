# cli: the amesh command (thin: parse, call core/io/engines, print).
add_library(amesh_cli_commands STATIC args.cpp report.cpp progress_line.cpp commands.cpp mesh_commands.cpp image_commands.cpp collide_command.cpp refine_command.cpp)
target_link_libraries(amesh_cli_commands PUBLIC amesh_io amesh_engines amesh_image amesh_refine)
amesh_warnings(amesh_cli_commands)

add_executable(amesh main.cpp)
target_link_libraries(amesh PRIVATE amesh_cli_commands)
amesh_use_huge_pages(amesh)
amesh_needs_worker(amesh)
amesh_warnings(amesh)
