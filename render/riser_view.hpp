#pragma once
// The VTK scene of a riser (issue 5), shared by the headless renderer and the desktop app:
// a full-height strip of the domain beside a magnified window at a chosen height, both
// with a fixed 2-D camera (parallel projection); particles as disks at their true size
// coloured by a chosen quantity; a gas field as an image under them with a scalar bar;
// optional gas velocity arrows; an overlay with the time and the live parameters.
//
// It draws from a Snapshot (a copy), never from the engine. It knows nothing of Qt: the
// caller supplies the render window (OSMesa headless, a QOpenGLWidget in the app).
#include <memory>
#include <optional>

#include "engine/snapshot.hpp"
#include "render/quantities.hpp"

class vtkRenderWindow;

namespace riser::render {

struct ViewOptions {
  ParticleColor color = ParticleColor::vertical_velocity;
  FieldKind field = FieldKind::solids_fraction;
  bool arrows = false;                // gas velocity arrows in the magnified window
  std::optional<double> zoom_center;  // m; unset: follow the densest region
  double zoom_height_m = 0.0;         // m shown in the magnified window; 0: fit the width
};

class RiserView {
 public:
  // Adds its renderers to `window` (which must outlive the view).
  explicit RiserView(vtkRenderWindow* window);
  ~RiserView();
  RiserView(const RiserView&) = delete;
  RiserView& operator=(const RiserView&) = delete;

  void set_options(const ViewOptions& options);
  const ViewOptions& options() const;

  // Rebuilds the pictures from `snapshot` and lays the viewports out for the window's
  // current size; call the window's Render() afterwards.
  void show(const Snapshot& snapshot);

  // The height the magnified window is centred on in the last show().
  double zoom_center() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The height (m) of the densest band of the solids fraction, for "follow the clusters":
// the rows of gas cells averaged over a window `band_m` tall.
double densest_height(const Snapshot& snapshot, double band_m);

}  // namespace riser::render
