# views/: what the studio shows. The Qt6 <-> VTK viewport bridge (vtk_viewport.h), the layers that
# turn a Mesh or an image into VTK actors (layers.h, the umbrella of palette.h: colours and legends,
# mesh_layer.h: highlights, clipping, picking, and overlay_layers.h: image, mask, marker; no Qt) and
# the linked bar charts (bar_chart.h, Qt Charts).
set(CMAKE_AUTOMOC ON)
add_library(amesh_views STATIC vtk_viewport.cpp palette.cpp layer_support.cpp mesh_layer.cpp
  overlay_layers.cpp save_file.cpp bar_chart.cpp history_chart.cpp rate_chart.cpp)
target_link_libraries(amesh_views PUBLIC amesh_io amesh_image Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts Qt6::Svg
  amesh_vtk VTK::RenderingOpenGL2 VTK::RenderingUI VTK::InteractionStyle VTK::RenderingAnnotation VTK::RenderingFreeType
  VTK::FiltersGeometry VTK::FiltersExtraction VTK::FiltersSources VTK::ImagingCore VTK::IOImage)
vtk_module_autoinit(TARGETS amesh_views MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType)
amesh_warnings(amesh_views)
