# app/: the Qt6 desktop application amesh-studio. The window and its parts live in a library so
# that the GUI tests drive the same widgets the program shows.
set(CMAKE_AUTOMOC ON)
add_library(amesh_app STATIC
  document.cpp commands.cpp jobs.cpp operations.cpp scene.cpp scene_camera.cpp image_panel.cpp quality_panel.cpp hull_panel.cpp collision_panel.cpp collision_panel_layout.cpp refine_panel.cpp refine_form.cpp refine_session.cpp dialogs.cpp
  image_preview.cpp image_curves.cpp image_report.cpp slider_spin.cpp
  widget_helpers.cpp job_status.cpp recent_files.cpp cell_table.cpp volume_panel.cpp clip_bar.cpp display_bar.cpp pointer_readout.cpp
  main_window.cpp window_menus.cpp window_actions.cpp)
target_link_libraries(amesh_app PUBLIC amesh_views amesh_engines amesh_image amesh_refine amesh_volume Qt6::Widgets Qt6::Concurrent)
amesh_warnings(amesh_app)

add_executable(amesh-studio main.cpp)
target_link_libraries(amesh-studio PRIVATE amesh_app)
amesh_use_huge_pages(amesh-studio)
amesh_needs_worker(amesh-studio)
amesh_warnings(amesh-studio)
install(TARGETS amesh-studio RUNTIME DESTINATION bin)
# Desktop integration: the launcher entry, the AppStream metadata, the mesh MIME types, the icon.
install(FILES ${PROJECT_SOURCE_DIR}/packaging/desktop/io.github.amesh.Studio.desktop DESTINATION share/applications)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/desktop/io.github.amesh.Studio.metainfo.xml DESTINATION share/metainfo)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/desktop/amesh-mime.xml DESTINATION share/mime/packages RENAME amesh.xml)
install(FILES ${PROJECT_SOURCE_DIR}/icons/amesh-studio.svg DESTINATION share/icons/hicolor/scalable/apps)
