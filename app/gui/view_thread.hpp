#pragma once
// Draws the riser view on its own thread (issue 6: the UI never stalls for drawing).
// The thread owns an off-screen VTK render window and a RiserView; the GUI asks for a
// picture of a snapshot and gets the finished QImage back. Requests that arrive while a
// picture is being drawn replace each other, so the view shows the newest snapshot and
// never falls behind. Every VTK call happens on this thread.
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <QImage>

#include "engine/snapshot.hpp"
#include "render/riser_view.hpp"

namespace riser::gui {

class ViewThread {
 public:
  // `ready` is called on the drawing thread after each picture; it must only post to the
  // GUI thread (QMetaObject::invokeMethod with a queued connection).
  explicit ViewThread(std::function<void()> ready);
  ~ViewThread();
  ViewThread(const ViewThread&) = delete;
  ViewThread& operator=(const ViewThread&) = delete;

  void request(std::shared_ptr<const Snapshot> snapshot, const render::ViewOptions& options, int width, int height);
  // The newest finished picture and the zoom centre it used.
  QImage image() const;
  double zoom_center() const;
  // Blocks until every request so far is drawn (for screenshots and tests).
  void wait_idle() const;

 private:
  struct Request {
    std::shared_ptr<const Snapshot> snapshot;
    render::ViewOptions options;
    int width, height;
  };
  void run();
  std::function<void()> ready_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::optional<Request> pending_;
  bool busy_ = false, quit_ = false;
  QImage image_;
  double zoom_center_ = 0.0;
  std::thread thread_;
};

}  // namespace riser::gui
