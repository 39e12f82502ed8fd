<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.amesh.Studio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>AGPL-3.0-or-later</project_license>
  <name>Adaptive Mesh Studio</name>
  <summary>Turn images into meshes, inspect and improve their quality</summary>
  <description>
    <p>
      Adaptive Mesh Studio meshes images (vertices where the colour changes, a constrained Delaunay
      triangulation), measures the quality of triangle and tetrahedral meshes as VTK's Verdict does,
      classifies their bad cells (daggers, blades, slivers, caps), extracts hulls and region
      interfaces, remeshes with TetGen or CGAL, refines meshes without ever making the worst cell
      worse, and previews collisions between two meshes along a path.
    </p>
    <p>It comes with the command-line tool amesh for the same work in scripts.</p>
  </description>
  <launchable type="desktop-id">io.github.amesh.Studio.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>Math</category>
  </categories>
  <provides>
    <binary>amesh-studio</binary>
    <binary>amesh</binary>
    <mediatype>model/vnd.amesh.vtu</mediatype>
    <mediatype>model/vnd.amesh.gmsh</mediatype>
    <mediatype>model/stl</mediatype>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-15"/>
  </releases>
</component>
