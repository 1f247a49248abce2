#pragma once
// The void fraction of the gas cells from the particle positions (MODEL.md 6): the exact
// area of each disk inside each cell, and the 2-D to 3-D conversion.
namespace riser {

// Area of the disk (centre cx, cy; radius r) inside the rectangle [x0, x1] x [y0, y1].
double disk_rectangle_overlap(double cx, double cy, double r, double x0, double y0, double x1,
                              double y1);

enum class PorosityModel {
  two_d,      // eps = eps_2D: the disks' area fraction used as it is
  hoomans3d,  // eps_3D = 1 - (2 / sqrt(pi sqrt 3)) (1 - eps_2D)^(3/2) (Hoomans et al. 1996)
};

// MODEL.md 6: maps the densest disk packing onto the densest sphere packing.
double void_fraction_3d(double eps_2d, PorosityModel model);

}  // namespace riser
