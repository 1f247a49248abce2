// Render time per frame (issue 5 target: 20,000 particles and a 16 x 400 field at
// 1280 x 720 in at most 50 ms), headless through OSMesa (llvmpipe), split into building
// the VTK data from a snapshot, drawing, and reading the picture back.
#include <benchmark/benchmark.h>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>

#include "render/image_io.hpp"
#include "render/osmesa_window.hpp"
#include "render/riser_view.hpp"
#include "render_test_scenes.hpp"

namespace {

void BM_RenderFrame(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  const bool read_back = state.range(1) != 0;
  riser::render::OsmesaWindow window(1280, 720);
  riser::render::RiserView view(window.window());
  riser::Snapshot s = riser::test::synthetic_riser(particles, 16, 400);
  view.show(s);
  window.window()->Render();  // compile the shaders outside the timing
  for (auto _ : state) {
    // A new state every frame, as in a movie: the particles move a little.
    for (double& y : s.y) y = y < 1.999 ? y + 1e-4 : 0.001;
    view.show(s);
    window.window()->Render();
    if (read_back) benchmark::DoNotOptimize(riser::render::capture(window.window()));
  }
  state.counters["particles"] = particles;
}
BENCHMARK(BM_RenderFrame)
    ->ArgsProduct({{2000, 20000}, {0, 1}})
    ->ArgNames({"particles", "read_back"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
