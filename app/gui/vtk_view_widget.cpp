#include "app/gui/vtk_view_widget.hpp"

#include <algorithm>

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

namespace riser::gui {

VtkViewWidget::VtkViewWidget(QWidget* parent) : QWidget(parent) {
  setMinimumSize(320, 240);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void VtkViewWidget::set_image(QImage image) {
  image_ = std::move(image);
  update();
}

void VtkViewWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  const QColor background(28, 31, 36);
  if (image_.isNull()) {
    p.fillRect(rect(), background);
    return;
  }
  p.drawImage(QPoint(0, 0), image_);
  if (image_.width() < width()) p.fillRect(image_.width(), 0, width() - image_.width(), height(), background);
  if (image_.height() < height()) p.fillRect(0, image_.height(), width(), height() - image_.height(), background);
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
