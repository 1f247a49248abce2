#pragma once
// The VTK view inside the Qt window (issue 6). VTK renders in its own off-screen OpenGL
// context (a GLX pbuffer from Debian's VTK 9.1) and the finished picture is painted into
// this widget as an image. Sharing Qt's context through a QOpenGLWidget and a
// vtkGenericOpenGLRenderWindow (what VTK 9.1's QVTKOpenGLNativeWidget does for Qt 5) was
// tried first: on Mesa's llvmpipe under Xvfb it gave corrupted frames whenever the widget
// was resized after creation (docs/user-guide.md, "The desktop app"). Separate contexts
// cost one read-back per frame and share no GL state.
#include <QImage>
#include <QWidget>
#include <vtkSmartPointer.h>

class vtkRenderWindow;

namespace riser::gui {

class VtkViewWidget : public QWidget {
  Q_OBJECT
 public:
  explicit VtkViewWidget(QWidget* parent = nullptr);
  ~VtkViewWidget() override;

  vtkRenderWindow* render_window() const;
  // Renders the VTK scene at the widget's size and repaints the widget with it.
  void render();
  const QImage& image() const { return image_; }

 signals:
  void wheel_turned(double steps);  // steps > 0: away from the user
  void dragged(double dy_fraction);  // upward drag as a fraction of the height
  void resized();

 protected:
  void paintEvent(QPaintEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;

 private:
  vtkSmartPointer<vtkRenderWindow> window_;
  QImage image_;
  double last_drag_y_ = 0.0;
};

}  // namespace riser::gui
