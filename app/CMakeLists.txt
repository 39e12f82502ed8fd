# app/: the Qt6 desktop application amesh-studio (main window, Document with its QUndoStack,
# panels, jobs, settings, menus). It is built here once the GUI issue lands; until then the
# folder holds no code, so that no placeholder window pretends to be the product.
