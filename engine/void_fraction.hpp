#pragma once
// The void fraction of the gas cells from the particle positions (MODEL.md 6): the exact
// area of each disk inside each cell, and the 2-D to 3-D conversion.
namespace riser {

// Area of the disk (centre cx, cy; radius r) inside the rectangle [x0, x1] x [y0, y1].
double disk_rectangle_overlap(double cx, double cy, double r, double x0, double y0, double x1,
                              double y1);

// Area of the disk of radius r on one side of a line at signed distance a from its centre
// (the part with x <= a, |a| <= r): the circular segment, r^2 (pi/2 + asin(a/r)) +
// a sqrt(r^2 - a^2). A disk narrower than a cell that crosses one grid line splits into
// this and the rest, with one asin instead of the general overlap's dozen.
double disk_area_below(double a, double r);

enum class PorosityModel {
  two_d,      // eps = eps_2D: the disks' area fraction used as it is
  hoomans3d,  // eps_3D = 1 - (2 / sqrt(pi sqrt 3)) (1 - eps_2D)^(3/2) (Hoomans et al. 1996)
};

// MODEL.md 6: maps the densest disk packing onto the densest sphere packing.
double void_fraction_3d(double eps_2d, PorosityModel model);

}  // namespace riser
