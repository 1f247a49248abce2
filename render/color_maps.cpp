#include "render/color_maps.hpp"

#include <vtkColorTransferFunction.h>

namespace riser::render {

vtkSmartPointer<vtkColorTransferFunction> make_color_map(ColorMap map, double low, double high) {
  auto f = vtkSmartPointer<vtkColorTransferFunction>::New();
  auto at = [&](double s) { return low + s * (high - low); };
  switch (map) {
    case ColorMap::cool_warm:
      f->SetColorSpaceToDiverging();
      f->AddRGBPoint(at(0.0), 0.230, 0.299, 0.754);
      f->AddRGBPoint(at(0.5), 0.865, 0.865, 0.865);
      f->AddRGBPoint(at(1.0), 0.706, 0.016, 0.150);
      break;
    case ColorMap::viridis: {
      // Nine samples of viridis, interpolated in Lab.
      static constexpr double kViridis[9][3] = {
          {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530}, {0.207, 0.372, 0.553},
          {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551}, {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318},
          {0.993, 0.906, 0.144}};
      f->SetColorSpaceToLab();
      for (int k = 0; k < 9; ++k) f->AddRGBPoint(at(k / 8.0), kViridis[k][0], kViridis[k][1], kViridis[k][2]);
      break;
    }
    case ColorMap::solids_on_white:
      f->SetColorSpaceToLab();
      f->AddRGBPoint(at(0.0), 1.0, 1.0, 1.0);
      f->AddRGBPoint(at(0.3), 0.78, 0.82, 0.88);
      f->AddRGBPoint(at(1.0), 0.20, 0.25, 0.35);
      break;
  }
  f->ClampingOn();
  return f;
}

}  // namespace riser::render
