#include "render/image_io.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>
#include <string_view>

#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "engine/atomic_file.hpp"

namespace riser::render {

vtkSmartPointer<vtkImageData> capture(vtkRenderWindow* window) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();  // the caller has just rendered; a second render would double the cost
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

void write_png(const std::filesystem::path& path, vtkImageData* image) {
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (!bytes || bytes->GetNumberOfValues() == 0) throw OutputError(path.string() + ": could not encode the PNG");
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                                               static_cast<std::size_t>(bytes->GetNumberOfValues())));
}

vtkSmartPointer<vtkImageData> read_png(const std::filesystem::path& path) {
  vtkNew<vtkPNGReader> reader;
  if (!std::filesystem::exists(path) || !reader->CanReadFile(path.string().c_str()))
    throw std::runtime_error(path.string() + ": missing or not a PNG image");
  reader->SetFileName(path.string().c_str());
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return image;
}

double image_difference(vtkImageData* a, vtkImageData* b) {
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  if (da[0] != db[0] || da[1] != db[1] || a->GetNumberOfScalarComponents() != b->GetNumberOfScalarComponents())
    return std::numeric_limits<double>::infinity();
  vtkNew<vtkImageDifference> diff;
  diff->SetInputData(a);
  diff->SetImageData(b);
  diff->Update();
  return diff->GetThresholdedError();
}

PixelComparison compare_pixels(vtkImageData* a, vtkImageData* b, int tolerance_levels) {
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  const int comps = std::min(a->GetNumberOfScalarComponents(), 3);
  PixelComparison result;
  if (da[0] != db[0] || da[1] != db[1] || comps != std::min(b->GetNumberOfScalarComponents(), 3)) return result;
  result.same_size = true;
  const long n = static_cast<long>(da[0]) * da[1];
  if (n == 0 || comps == 0) {
    result.differing_fraction = result.mean_difference = 0.0;
    return result;
  }
  const auto* pa = static_cast<const unsigned char*>(a->GetScalarPointer());
  const auto* pb = static_cast<const unsigned char*>(b->GetScalarPointer());
  const int stride_a = a->GetNumberOfScalarComponents(), stride_b = b->GetNumberOfScalarComponents();
  long differing = 0;
  double total = 0.0;
  for (long k = 0; k < n; ++k) {
    int worst = 0;
    for (int c = 0; c < comps; ++c) {
      const int d = std::abs(static_cast<int>(pa[k * stride_a + c]) - static_cast<int>(pb[k * stride_b + c]));
      worst = std::max(worst, d);
      total += d;
    }
    differing += worst > tolerance_levels;
  }
  result.differing_fraction = static_cast<double>(differing) / static_cast<double>(n);
  result.mean_difference = total / static_cast<double>(n * comps);
  return result;
}

double non_background_fraction(vtkImageData* image) {
  int d[3];
  image->GetDimensions(d);
  const int comps = image->GetNumberOfScalarComponents();
  const auto* px = static_cast<const unsigned char*>(image->GetScalarPointer());
  const long n = static_cast<long>(d[0]) * d[1];
  if (n == 0) return 0.0;
  std::map<unsigned, long> counts;
  auto key = [&](long k) {
    unsigned v = 0;
    for (int c = 0; c < std::min(comps, 3); ++c) v = (v << 8) | px[k * comps + c];
    return v;
  };
  for (long k = 0; k < n; ++k) ++counts[key(k)];
  long most = 0;
  for (const auto& [colour, count] : counts) most = std::max(most, count);
  return static_cast<double>(n - most) / static_cast<double>(n);
}

}  // namespace riser::render
