#pragma once
// Clustering where there is no gas grid to find clusters on (MODEL.md 8 needs one): the
// index of dispersion of the particle counts in square cells, var(N) / mean(N). A Poisson
// scatter gives 1; hard disks at equilibrium spread more evenly, to the structure factor
// S(0) (Hansen & McDonald, Theory of Simple Liquids, 2.4); clusters, as in a cooling
// granular gas (Goldhirsch & Zanetti, PRL 70, 1619, 1993), give many times 1.
#include "engine/particles.hpp"

namespace riser {

// The cell side the outputs use: ten diameters, so that a cell holds a dozen particles at
// an area fraction of 0.1 and a cluster band a few diameters thick fills some cells.
constexpr double kDispersionCellDiameters = 10.0;

struct CountDispersion {
  double index = 0.0;      // var(N) / mean(N) over the cells; 0 with no particles
  double mean_count = 0.0;
  int nx = 0, ny = 0;      // cells across and up
};

// Cells as near cell_side_m as tile the width x height domain exactly (at least one per
// axis); particles outside the domain are not counted.
CountDispersion count_dispersion(const ParticleArrays& p, double width_m, double height_m, double cell_side_m);
// Over a scene's domain in cells of kDispersionCellDiameters: what the outputs and the
// app report.
struct Scene;
CountDispersion count_dispersion(const ParticleArrays& p, const Scene& scene);

}  // namespace riser
