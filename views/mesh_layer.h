// The mesh a viewport shows: built into a vtkUnstructuredGrid once and re-coloured cheaply, with
// its highlighted cells, clipping, placement and picking.
// No Qt here: the same layer renders in the studio's viewport and in offscreen rendering tests.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <map>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "core/classify.h"
#include "core/mesh.h"
#include "core/transform.h"
#include "views/palette.h"

class vtkActor;
class vtkCellPicker;
class vtkDataSetSurfaceFilter;
class vtkExtractGeometry;
class vtkIdList;
class vtkLookupTable;
class vtkPlane;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkScalarBarActor;
class vtkUnstructuredGrid;

namespace amesh::views {

class MeshLayer {
 public:
  // `neighbours` (core/topology.h cell_neighbours, optional): for tetrahedra the layer draws the
  // boundary faces and the outline of highlighted cells from it directly (no VTK surface filter);
  // computed here when not given.
  explicit MeshLayer(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const std::vector<Index>> neighbours = nullptr);
  ~MeshLayer();
  MeshLayer(const MeshLayer&) = delete;
  MeshLayer& operator=(const MeshLayer&) = delete;

  const Mesh& mesh() const { return *mesh_; }
  void add_to(vtkRenderer* renderer);
  void remove_from(vtkRenderer* renderer);
  void set_visible(bool visible);
  bool visible() const { return visible_; }

  // Per-cell values for Colouring::Quality (NaN/inf drawn grey), their range and legend title.
  void set_quality(const std::vector<double>& values, double lower, double upper, const std::string& title,
                   bool low_is_bad);
  void set_classes(const Classification& classification);
  // The region legend's labels (a hull's region pairs "1 | 2", "1 | outside"); default: the ids.
  void set_region_names(const std::map<Index, std::string>& names);
  // The region colouring's colour of these regions (RGB 0..1), e.g. a 3D image's label colours so
  // that its mesh and its slices agree.
  void set_region_colours(const std::map<Index, std::array<double, 3>>& colours);
  void set_colouring(Colouring colouring);
  Colouring colouring() const { return colouring_; }
  bool has_image_colours() const { return has_colours_; }
  // Whether the layer has what the colouring draws (quality values, classes, image colours,
  // regions); without it the layer is drawn solid.
  bool can_colour(Colouring colouring) const;
  void set_edges(bool on);
  void set_wireframe(bool on);
  void set_opacity(double opacity);
  double opacity() const { return opacity_; }
  // The size of drawn vertices (point meshes) in pixels.
  void set_point_size(double pixels);
  double point_size() const;
  bool edges() const;
  bool wireframe() const;
  void set_solid_colour(double r, double g, double b);
  static constexpr std::array<double, 3> kSolidColour{0.62, 0.72, 0.84};
  // The colour of highlighted cells (default orange) and of their edges.
  void set_highlight_colour(const std::array<double, 3>& fill, const std::array<double, 3>& edges);
  // Whether highlighted cells show their edges (default on).
  void set_highlight_edges(bool on);
  static constexpr std::array<double, 3> kHighlightColour = views::kHighlightColour,
                                         kHighlightEdges = views::kHighlightEdges;
  // Highlighted cells are drawn on top, whole (for tetrahedra inside the mesh too), while the
  // rest of the mesh fades. Empty: no highlight. The clipping plane applies to them too: only
  // those the clip keeps are drawn.
  void set_highlight(const std::vector<Index>& cells);
  const std::vector<Index>& highlight() const { return highlight_; }
  // Drawn translucent (faded behind a highlight, or with an opacity below 1).
  bool translucent() const { return visible_ && ((!highlight_.empty() && mesh_->dimension == 3) || opacity_ < 1.0); }
  // The highlighted cells that are drawn (those the clipping plane keeps).
  std::size_t drawn_highlight_count() const { return drawn_highlight_; }
  // Above this many highlighted cells they are drawn as dots at their centres, not whole: their
  // outline would be hundreds of thousands of faces (650,000 for a bin of the 1M-cell box), which
  // a software renderer draws in a third of a second.
  static constexpr std::size_t kDotsAbove = 100000;
  bool highlight_as_dots() const { return dots_; }
  // Whether the clipping plane keeps the cell (always when clipping is off).
  bool kept_by_clip(Index cell) const;
  // Where the layer is drawn (the mesh is not changed). Picking and cell_centre follow it.
  void set_transform(const Transform& t);
  const Transform& transform() const { return transform_; }
  // Whether the legend may show (Scene shows one legend at a time).
  void set_legend_allowed(bool allowed);
  // Clipping keeps the cells on the negative side of the plane through the given fraction of the
  // bounding box along `axis` (0 x, 1 y, 2 z), whole cells included (no cut faces).
  void set_clip(bool on, int axis = 0, double fraction = 0.5);
  bool clipped() const { return clip_on_; }

  // The mesh cell under display position (x, y) of `renderer`, if any, and the picked point.
  std::optional<Index> pick(vtkRenderer* renderer, int x, int y, std::array<double, 3>* position = nullptr) const;
  std::array<double, 6> bounds() const;                 // of the mesh's own points
  std::array<double, 6> world_bounds() const;           // with the transform applied
  std::array<double, 3> cell_centre(Index cell) const;  // with the transform applied
  double cell_size(Index cell) const;
  // The legend for the active colouring (hidden for solid and image colours).
  vtkScalarBarActor* legend() const;

 private:
  void rebuild_colouring();
  void update_highlight_cells();
  // The faces of `cells` (all cells when null) that face away from the set: polygons over the
  // grid's points with the source cell of every face in "mesh_cell".
  vtkSmartPointer<vtkPolyData> outline(const std::vector<Index>* cells);
  // Copies the grid's cell array `name` onto the boundary faces (by their source cells).
  void gather_to_boundary(const char* name);
  std::shared_ptr<const Mesh> mesh_;
  bool highlight_edges_ = true;
  std::shared_ptr<const std::vector<Index>> neighbours_;
  // The volume grid with every cell, built when clipping first needs it (a million tetrahedra
  // cost 40 MB and a tenth of a second that opening a mesh does not spend). holder_ has the
  // points and the per-cell and per-vertex arrays, which the grid shares.
  vtkUnstructuredGrid* grid();
  vtkSmartPointer<vtkUnstructuredGrid> holder_;
  vtkSmartPointer<vtkUnstructuredGrid> grid_;
  std::array<double, 6> bounds_{};
  vtkSmartPointer<vtkPolyData> boundary_;       // the faces drawn without clipping
  vtkSmartPointer<vtkIdList> boundary_source_;  // their cells
  vtkSmartPointer<vtkPolyData> highlight_poly_;
  std::vector<char> in_set_;
  vtkSmartPointer<vtkExtractGeometry> clip_;
  vtkSmartPointer<vtkPlane> plane_;
  vtkSmartPointer<vtkDataSetSurfaceFilter> surface_;
  vtkSmartPointer<vtkPolyDataMapper> mapper_;
  vtkSmartPointer<vtkActor> actor_;
  vtkSmartPointer<vtkActor> highlight_actor_;
  vtkSmartPointer<vtkLookupTable> quality_lut_, class_lut_, region_lut_;
  vtkSmartPointer<vtkScalarBarActor> legend_;
  vtkSmartPointer<vtkCellPicker> picker_;
  Colouring colouring_ = Colouring::Solid;
  std::vector<Index> highlight_;
  std::size_t drawn_highlight_ = 0;
  bool dots_ = false;
  Transform transform_;
  int clip_axis_ = 0;
  double clip_at_ = 0.0;
  bool legend_allowed_ = true;
  bool has_colours_ = false;
  bool has_quality_ = false;
  bool has_classes_ = false;
  bool clip_on_ = false;
  bool visible_ = true;
  double opacity_ = 1.0;
  std::string quality_title_ = "quality";
};

}  // namespace amesh::views
