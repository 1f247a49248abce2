#include "app/gui/view_thread.hpp"

#include <algorithm>

#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>

namespace riser::gui {

ViewThread::ViewThread(std::function<void()> ready) : ready_(std::move(ready)) {
  thread_ = std::thread([this] { run(); });
}

ViewThread::~ViewThread() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void ViewThread::request(std::shared_ptr<const Snapshot> snapshot, const render::ViewOptions& options, int width,
                         int height) {
  {
    std::lock_guard lock(mutex_);
    pending_ = Request{std::move(snapshot), options, std::max(width, 64), std::max(height, 64)};
  }
  changed_.notify_all();
}

QImage ViewThread::image() const {
  std::lock_guard lock(mutex_);
  return image_;
}

double ViewThread::zoom_center() const {
  std::lock_guard lock(mutex_);
  return zoom_center_;
}

void ViewThread::wait_idle() const {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !pending_ && !busy_; });
}

void ViewThread::run() {
  // VTK's off-screen X window (a GLX pbuffer), created and used on this thread only.
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  render::RiserView view(window);
  for (;;) {
    Request r;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return quit_ || pending_; });
      if (quit_) break;
      r = std::move(*pending_);
      pending_.reset();
      busy_ = true;
    }
    const int* size = window->GetSize();
    if (size[0] != r.width || size[1] != r.height) window->SetSize(r.width, r.height);
    view.set_options(r.options);
    view.show(*r.snapshot);
    window->Render();
    vtkNew<vtkUnsignedCharArray> pixels;
    window->GetPixelData(0, 0, r.width - 1, r.height - 1, 0, pixels, 0);
    // RGB rows from the bottom up: flip into a QImage.
    QImage image(r.width, r.height, QImage::Format_RGB888);
    const unsigned char* src = pixels->GetPointer(0);
    for (int row = 0; row < r.height; ++row)
      std::copy_n(src + static_cast<std::size_t>(r.height - 1 - row) * r.width * 3,
                  static_cast<std::size_t>(r.width) * 3, image.scanLine(row));
    {
      std::lock_guard lock(mutex_);
      image_ = std::move(image);
      zoom_center_ = view.zoom_center();
      busy_ = false;
    }
    changed_.notify_all();
    if (ready_) ready_();
  }
  window->Finalize();
}

}  // namespace riser::gui
