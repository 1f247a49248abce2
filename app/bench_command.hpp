#pragma once
// `riser bench`: run time measured against error and against the features a scene uses
// (issue 7, docs/performance.md).
//   riser bench accuracy [--out DIR] [--quick]   cases with a known answer, each numerical
//                                                 knob swept: accuracy.csv, accuracy.md and
//                                                 (with render/) accuracy.png
//   riser bench features [--out DIR] [--steps N] the riser with each feature off in turn:
//                                                 features.csv, features.md
#include <string>

namespace CLI {
class App;
}

namespace riser::app {

struct BenchOptions {
  std::string kind;  // accuracy, features
  std::string out = "bench-out";
  bool quick = false;
  int steps = 2000;
};

CLI::App* add_bench_command(CLI::App& app, BenchOptions& o);
int run_bench(const BenchOptions& o);

}  // namespace riser::app
