#pragma once
// Headless frames on a second core: the engine hands Snapshots to a render thread, which
// owns the OSMesa window and the RiserView and writes numbered PNG frames. The engine goes
// on stepping while a frame is drawn; it waits only if the renderer falls `capacity` frames
// behind, since a movie must not drop frames.
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "engine/snapshot.hpp"
#include "render/riser_view.hpp"

namespace riser::render {

struct FrameSettings {
  std::filesystem::path dir;
  int width = 1280, height = 720;
  ViewOptions view;
  std::size_t capacity = 8;
};

class FramePipeline {
 public:
  explicit FramePipeline(FrameSettings settings);
  ~FramePipeline();  // finishes the frames in the queue
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // Queues a frame; rethrows here an error the render thread met (a frame it could not write).
  void submit(Snapshot snapshot);
  // Waits until every queued frame is written; returns how many frames were written.
  int finish();
  // Wall seconds the render thread spent drawing and writing, in total.
  double render_seconds() const;

 private:
  void run();
  FrameSettings settings_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Snapshot> queue_;
  bool closing_ = false, busy_ = false;
  int written_ = 0;
  double render_seconds_ = 0.0;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace riser::render
