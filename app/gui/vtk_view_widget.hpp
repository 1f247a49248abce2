#pragma once
// The riser view inside the Qt window (issue 6): it shows the pictures that ViewThread
// draws with VTK in its own off-screen OpenGL context (a GLX pbuffer from Debian's
// VTK 9.1), and turns mouse drags and wheel turns into signals.
//
// Sharing Qt's context through a QOpenGLWidget and a vtkGenericOpenGLRenderWindow (what
// VTK 9.1's QVTKOpenGLNativeWidget does for Qt 5) was built first: on Mesa's llvmpipe
// under Xvfb its frames came out corrupted once the widget had been resized after VTK made
// its framebuffers (docs/user-guide.md). A separate context shares no GL state, and on its
// own thread it never stalls the GUI.
#include <QImage>
#include <QWidget>

namespace riser::gui {

class VtkViewWidget : public QWidget {
  Q_OBJECT
 public:
  explicit VtkViewWidget(QWidget* parent = nullptr);
  void set_image(QImage image);
  const QImage& image() const { return image_; }

 signals:
  void wheel_turned(double steps);   // steps > 0: away from the user
  void dragged(double dy_fraction);  // upward drag as a fraction of the height
  void resized();

 protected:
  void paintEvent(QPaintEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;

 private:
  QImage image_;
  double last_drag_y_ = 0.0;
};

}  // namespace riser::gui
