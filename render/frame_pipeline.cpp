#include "render/frame_pipeline.hpp"

#include <chrono>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>

#include "render/image_io.hpp"
#include "render/movie.hpp"
#include "render/osmesa_window.hpp"

namespace riser::render {

FramePipeline::FramePipeline(FrameSettings settings) : settings_(std::move(settings)) {
  thread_ = std::thread([this] { run(); });
}

FramePipeline::~FramePipeline() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FramePipeline::submit(Snapshot snapshot) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < settings_.capacity || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back(std::move(snapshot));
  lock.unlock();
  changed_.notify_all();
}

int FramePipeline::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
  return written_;
}

double FramePipeline::render_seconds() const {
  std::lock_guard lock(mutex_);
  return render_seconds_;
}

void FramePipeline::run() {
  try {
    // Every VTK call happens on this thread, which owns the OpenGL context.
    OsmesaWindow window(settings_.width, settings_.height);
    RiserView view(window.window());
    view.set_options(settings_.view);
    for (;;) {
      Snapshot s;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;
        s = std::move(queue_.front());
        queue_.pop_front();
        busy_ = true;
      }
      changed_.notify_all();
      const auto start = std::chrono::steady_clock::now();
      view.show(s);
      window.window()->Render();
      write_png(settings_.dir / frame_name(written_), capture(window.window()));
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      {
        std::lock_guard lock(mutex_);
        ++written_;
        render_seconds_ += spent;
        busy_ = false;
      }
      changed_.notify_all();
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    busy_ = false;
    queue_.clear();
  }
  changed_.notify_all();
}

}  // namespace riser::render
