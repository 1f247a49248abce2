#pragma once
// The image-baseline check shared by the render and app tests: a picture must match its
// committed baseline in resources/baselines pixel by pixel. A missing baseline fails the
// test and leaves the picture as a candidate in the build directory, never in the source
// tree: a person looks at it and commits it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <vtkImageData.h>

#include "render/image_io.hpp"

namespace riser::test {

// The same scene drawn by the same software rasteriser differs at most on anti-aliased
// edges: a few pixels, by a few levels. A colour map shifted by more than 16 levels, or a
// layer of particles gone, changes thousands of pixels
// (Render.TheBaselineCheckCatchesAMissingLayerAndAShiftedColourMap breaks each on purpose
// and sees this check fail).
inline constexpr int kBaselineToleranceLevels = 16;
inline constexpr double kBaselineDifferingFraction = 0.002;
inline constexpr double kBaselineMeanLevels = 0.5;

inline bool within_baseline_tolerance(const render::PixelComparison& c) {
  return c.same_size && c.differing_fraction <= kBaselineDifferingFraction && c.mean_difference <= kBaselineMeanLevels;
}

inline std::filesystem::path baseline_path(const std::string& name) {
  return std::filesystem::path(RISER_RESOURCES_DIR) / "baselines" / (name + ".png");
}

inline ::testing::AssertionResult matches_baseline(vtkImageData* image, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path baseline = baseline_path(name);
  const fs::path candidates = RISER_BASELINE_CANDIDATES_DIR;
  fs::create_directories(candidates);
  const fs::path candidate = candidates / (name + ".png");
  render::write_png(candidate, image);
  if (!fs::exists(baseline))
    return ::testing::AssertionFailure() << "no baseline " << baseline << "; this run's picture is " << candidate
                                         << ": look at it, and copy it there to make it the baseline";
  const render::PixelComparison c = render::compare_pixels(image, render::read_png(baseline), kBaselineToleranceLevels);
  if (within_baseline_tolerance(c))
    return ::testing::AssertionSuccess() << name << ": " << c.differing_fraction << " of the pixels differ";
  return ::testing::AssertionFailure() << name << " differs from " << baseline << ": "
                                       << (c.same_size ? "" : "another size; ") << c.differing_fraction * 100.0
                                       << " % of the pixels by more than " << kBaselineToleranceLevels
                                       << " levels (at most " << kBaselineDifferingFraction * 100.0 << " %), mean "
                                       << c.mean_difference << " levels (at most " << kBaselineMeanLevels
                                       << "); this run's picture is " << candidate;
}

}  // namespace riser::test
