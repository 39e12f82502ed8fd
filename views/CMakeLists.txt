# views/: VTK viewports (the Qt6 QOpenGLWidget bridge), Qt Charts and the mapping from a Mesh to
# its rendered form. The Mesh <-> vtkUnstructuredGrid conversion it will use already lives in the
# I/O layer (core/io/vtk_grid.h). Built here once the GUI issue lands.
