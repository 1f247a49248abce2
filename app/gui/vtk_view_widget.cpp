#include "app/gui/vtk_view_widget.hpp"

#include <algorithm>

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <vtkImageData.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>

namespace riser::gui {

VtkViewWidget::VtkViewWidget(QWidget* parent) : QWidget(parent) {
  window_ = vtkSmartPointer<vtkRenderWindow>::New();
  window_->SetOffScreenRendering(1);
  window_->SetMultiSamples(0);
  window_->SetSize(std::max(width(), 64), std::max(height(), 64));
  setMinimumSize(320, 240);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

VtkViewWidget::~VtkViewWidget() { window_->Finalize(); }

vtkRenderWindow* VtkViewWidget::render_window() const { return window_; }

void VtkViewWidget::render() {
  const int w = std::max(width(), 64), h = std::max(height(), 64);
  const int* size = window_->GetSize();
  if (size[0] != w || size[1] != h) window_->SetSize(w, h);
  window_->Render();
  // RGB rows from the bottom up: flip into a QImage.
  vtkNew<vtkUnsignedCharArray> pixels;
  window_->GetPixelData(0, 0, w - 1, h - 1, 0, pixels, 0);
  QImage image(w, h, QImage::Format_RGB888);
  const unsigned char* src = pixels->GetPointer(0);
  for (int row = 0; row < h; ++row)
    std::copy_n(src + static_cast<std::size_t>(h - 1 - row) * w * 3, static_cast<std::size_t>(w) * 3,
                image.scanLine(row));
  image_ = std::move(image);
  update();
}

void VtkViewWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  if (image_.isNull()) {
    p.fillRect(rect(), QColor(28, 31, 36));
    return;
  }
  p.drawImage(QPoint(0, 0), image_);
  if (image_.width() < width() || image_.height() < height()) {
    p.fillRect(image_.width(), 0, width() - image_.width(), height(), QColor(28, 31, 36));
    p.fillRect(0, image_.height(), width(), height() - image_.height(), QColor(28, 31, 36));
  }
}

void VtkViewWidget::resizeEvent(QResizeEvent*) { emit resized(); }

void VtkViewWidget::wheelEvent(QWheelEvent* e) {
  emit wheel_turned(e->angleDelta().y() / 120.0);
  e->accept();
}

void VtkViewWidget::mousePressEvent(QMouseEvent* e) {
  last_drag_y_ = e->position().y();
  e->accept();
}

void VtkViewWidget::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton) {
    emit dragged((e->position().y() - last_drag_y_) / std::max(1, height()));
    last_drag_y_ = e->position().y();
  }
  e->accept();
}

}  // namespace riser::gui
