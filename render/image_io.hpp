#pragma once
// Pictures in and out of a render window: capture, PNG files (written atomically), and the
// comparisons the image-baseline tests use.
#include <filesystem>

#include <vtkSmartPointer.h>

class vtkImageData;
class vtkRenderWindow;

namespace riser::render {

// The window's current picture (RGB), after a Render().
vtkSmartPointer<vtkImageData> capture(vtkRenderWindow* window);

// Throws riser::OutputError naming the path if the file cannot be written.
void write_png(const std::filesystem::path& path, vtkImageData* image);
// Throws std::runtime_error naming the path if it is missing or not a PNG.
vtkSmartPointer<vtkImageData> read_png(const std::filesystem::path& path);

// vtkImageDifference's thresholded error between two images of the same size (0 for equal
// images; it forgives pixels within a small colour distance of a neighbour); infinity when
// the sizes differ.
double image_difference(vtkImageData* a, vtkImageData* b);

// A pixel-by-pixel comparison of two images of the same size, with no neighbour forgiven:
// what the baseline tests require, so that a changed colour map or a missing layer fails.
struct PixelComparison {
  bool same_size = false;
  double differing_fraction = 1.0;  // pixels with a channel more than the tolerance apart
  double mean_difference = 255.0;   // colour levels, mean over every channel of every pixel
};
PixelComparison compare_pixels(vtkImageData* a, vtkImageData* b, int tolerance_levels);

// Fraction of pixels that differ from the most common colour: 0 for a blank frame.
double non_background_fraction(vtkImageData* image);

}  // namespace riser::render
