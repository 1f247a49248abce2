#pragma once
// Colour maps for RiserView: perceptually ordered, readable on a projector.
#include <vtkSmartPointer.h>

class vtkColorTransferFunction;

namespace riser::render {

enum class ColorMap {
  cool_warm,      // diverging blue - grey - red about the middle (Moreland 2009)
  viridis,        // sequential (van der Walt and Smith 2015)
  solids_on_white // sequential white (no solids) to dark slate (dense), like a photograph
};

// A transfer function over [low, high].
vtkSmartPointer<vtkColorTransferFunction> make_color_map(ColorMap map, double low, double high);

}  // namespace riser::render
