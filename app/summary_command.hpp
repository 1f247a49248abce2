#pragma once
// `riser summary RUN... [--label L...] [--only Q...] [--csv FILE]`: the averaging window's readings of
// finished riser runs in one table (summary.json's window, the wall-cluster histogram).
// Runs given the same label are one case run with several seeds: they are combined into
// one estimate with the error bars of engine/ensemble.hpp.
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace riser::app {

struct SummaryOptions {
  std::vector<std::string> runs;
  std::vector<std::string> labels;
  std::vector<std::string> only;  // these quantities only, in this order (default: all)
  std::string csv;                 // also write the long table here
};

CLI::App* add_summary_command(CLI::App& app, SummaryOptions& o);
int run_summary(const SummaryOptions& o);

}  // namespace riser::app
