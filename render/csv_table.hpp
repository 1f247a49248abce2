#pragma once
// RiserLab's own CSV outputs read back for plots: '#' comment lines, one header line,
// numeric rows.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace riser::render {

struct CsvTable {
  std::vector<std::string> comments;  // without the '#'
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  bool has(const std::string& name) const;
  // Throws std::runtime_error naming the column and the columns there are.
  std::vector<double> column(const std::string& name) const;
  std::filesystem::path source;
};

// Throws std::runtime_error naming the file and line of what cannot be read.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace riser::render
