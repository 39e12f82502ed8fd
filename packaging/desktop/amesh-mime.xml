<?xml version="1.0" encoding="UTF-8"?>
<!-- Mesh formats Adaptive Mesh Studio opens (shared-mime-info; installed as
     share/mime/packages/amesh.xml). STL is the freedesktop type model/stl. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="model/vnd.amesh.vtu">
    <comment>VTK XML unstructured grid</comment>
    <sub-class-of type="application/xml"/>
    <glob pattern="*.vtu"/>
    <magic><match type="string" offset="0:256" value="&lt;VTKFile type=&quot;UnstructuredGrid&quot;"/></magic>
  </mime-type>
  <mime-type type="model/vnd.amesh.vtk">
    <comment>legacy VTK data file</comment>
    <glob pattern="*.vtk"/>
    <magic><match type="string" offset="0" value="# vtk DataFile"/></magic>
  </mime-type>
  <mime-type type="model/vnd.amesh.gmsh">
    <comment>Gmsh mesh</comment>
    <glob pattern="*.msh"/>
    <magic><match type="string" offset="0" value="$MeshFormat"/></magic>
  </mime-type>
  <mime-type type="model/vnd.amesh.medit">
    <comment>Medit mesh</comment>
    <glob pattern="*.mesh"/>
  </mime-type>
  <mime-type type="model/vnd.amesh.off">
    <comment>Object File Format surface</comment>
    <glob pattern="*.off"/>
    <magic><match type="string" offset="0" value="OFF"/></magic>
  </mime-type>
  <mime-type type="model/vnd.amesh.ply">
    <comment>PLY polygon file</comment>
    <glob pattern="*.ply"/>
    <magic><match type="string" offset="0" value="ply"/></magic>
  </mime-type>
  <mime-type type="model/vnd.amesh.tetgen-node">
    <comment>TetGen / Triangle node file</comment>
    <glob pattern="*.node"/>
  </mime-type>
  <mime-type type="model/vnd.amesh.tetgen-poly">
    <comment>TetGen / Triangle piecewise linear complex</comment>
    <glob pattern="*.poly"/>
  </mime-type>
</mime-info>
