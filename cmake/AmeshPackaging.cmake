# Debian package (CPack): one package, amesh-studio, with the studio, the amesh CLI, the engines'
# worker, the image plugin, the Python module, the desktop integration and the manual pages.
# packaging/build-deb.sh builds it; Depends come from the shared libraries (dpkg-shlibdeps) plus
# what the Python module needs at run time.
set(AMESH_DOC_DIR share/doc/amesh-studio)

# The Debian copyright file (machine-readable format) with the full AGPL text of LICENSE, and the
# Debian changelog, compressed reproducibly (gzip -n) as the Debian policy wants.
file(READ ${PROJECT_SOURCE_DIR}/LICENSE amesh_license)
string(FIND "${amesh_license}" "GNU AFFERO GENERAL PUBLIC LICENSE" amesh_agpl_at)
string(SUBSTRING "${amesh_license}" ${amesh_agpl_at} -1 amesh_agpl)
string(REGEX REPLACE "\n\n" "\n.\n" amesh_agpl "${amesh_agpl}")
string(REGEX REPLACE "\n" "\n " amesh_agpl "${amesh_agpl}")
string(REGEX REPLACE "\n $" "\n" amesh_agpl "${amesh_agpl}")
file(WRITE ${CMAKE_BINARY_DIR}/package/copyright
"Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/
Upstream-Name: Adaptive Mesh Studio
Source: https://github.com/amesh/amesh-studio

Files: *
Copyright: 2026 the Adaptive Mesh Studio developers
License: AGPL-3+

License: AGPL-3+
 ${amesh_agpl}")
file(WRITE ${CMAKE_BINARY_DIR}/package/changelog.Debian
"amesh-studio (${PROJECT_VERSION}-1) unstable; urgency=medium

  * Adaptive Mesh Studio ${PROJECT_VERSION}: the studio, the amesh command, the
    Python module amesh and the desktop integration.

 -- Adaptive Mesh Studio developers <amesh-studio@users.noreply.github.com>  Tue, 15 Dec 2026 12:00:00 +0000
")
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/package/changelog.Debian.gz
                   COMMAND gzip -9nf -k ${CMAKE_BINARY_DIR}/package/changelog.Debian
                   DEPENDS ${CMAKE_BINARY_DIR}/package/changelog.Debian VERBATIM)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/package/amesh-studio.1.gz
                   COMMAND gzip -9n -c ${PROJECT_SOURCE_DIR}/packaging/desktop/amesh-studio.1 > ${CMAKE_BINARY_DIR}/package/amesh-studio.1.gz
                   DEPENDS ${PROJECT_SOURCE_DIR}/packaging/desktop/amesh-studio.1)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/package/amesh.1.gz
                   COMMAND gzip -9n -c ${CMAKE_BINARY_DIR}/share/man/man1/amesh.1 > ${CMAKE_BINARY_DIR}/package/amesh.1.gz
                   DEPENDS amesh)
add_custom_target(amesh_package_files ALL DEPENDS ${CMAKE_BINARY_DIR}/package/changelog.Debian.gz
                  ${CMAKE_BINARY_DIR}/package/amesh-studio.1.gz ${CMAKE_BINARY_DIR}/package/amesh.1.gz)
install(FILES ${CMAKE_BINARY_DIR}/package/copyright ${CMAKE_BINARY_DIR}/package/changelog.Debian.gz DESTINATION ${AMESH_DOC_DIR})
install(FILES ${CMAKE_BINARY_DIR}/package/amesh.1.gz ${CMAKE_BINARY_DIR}/package/amesh-studio.1.gz DESTINATION share/man/man1)
install(FILES ${PROJECT_SOURCE_DIR}/resources/samples/box-bad-cells.mesh ${PROJECT_SOURCE_DIR}/resources/samples/square-bad-cells.msh
              ${PROJECT_SOURCE_DIR}/resources/samples/shapes.png DESTINATION share/amesh-studio/samples)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME amesh-studio)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "Adaptive Mesh Studio developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "adaptive mesh generation: image meshing, mesh quality, hulls, refinement")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "Adaptive Mesh Studio developers <amesh-studio@users.noreply.github.com>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://github.com/amesh/amesh-studio")
# CPack writes the summary as the synopsis and indents these lines (an empty line: " .").
set(CPACK_PACKAGE_DESCRIPTION "Adaptive Mesh Studio turns images into triangle meshes, measures and
classifies the cells of triangle and tetrahedral meshes (the quality measures
of VTK's Verdict; daggers, blades, slivers, caps), extracts hulls and region
interfaces, remeshes with TetGen or CGAL, improves meshes without making the
worst cell worse and previews collisions between two meshes along a path.

The package holds the desktop studio (amesh-studio), the command-line tool
amesh and the Python module amesh (numpy arrays, meshio conversion).")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The netgen engine's plugin needs nglib, which lives in its own folder (the worker opens it by
# its path): dpkg-shlibdeps is told where to look.
get_filename_component(AMESH_NGLIB_FOLDER ${AMESH_NGLIB} DIRECTORY)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${AMESH_NGLIB_FOLDER})
# dpkg-shlibdeps cannot see what Python loads: the interpreter the module was built for and numpy.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}.99), python3-numpy, shared-mime-info, desktop-file-utils")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-meshio, python3-distributed")
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/package)
include(CPack)
