#pragma once
// Writes a file so that readers see either the old or the complete new content, never a
// part: the text goes to a temporary file in the same directory, is flushed to disk and is
// renamed over the target.
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace riser {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputError naming the path on any failure; the target is then untouched.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace riser
