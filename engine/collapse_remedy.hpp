#pragma once
// Remedies for inelastic collapse (MODEL.md 2). With e < 1 a group of particles can collide
// infinitely often in finite time; a hard-sphere code must make such a burst finite.

namespace riser {

enum class CollapseModel {
  none,          // no remedy: only the event cap stops a collapsing step
  tc,            // TC model (Luding and McNamara 1998): a collision is elastic when either
                 // partner's previous collision was less than tc_s ago
  normal_speed,  // elastic below a normal approach speed
};

struct CollapseRemedy {
  CollapseModel model = CollapseModel::tc;
  // Below the Hertzian contact time of 0.5 mm glass beads (~1e-6 s at 1 m/s): with 1e-6 s a
  // resting bed under gravity rattles elastically and costs 30 times more collisions per
  // step (docs/model.md); any tc > 0 still ends a collapse, whose intervals shrink to zero.
  double tc_s = 1.0e-7;
  double min_normal_speed_m_s = 1.0e-5;

  // True when the collision of partners last hit at times last_a, last_b (s), happening at
  // time now with normal approach speed cn, must be made elastic.
  bool makes_elastic(double now, double last_a, double last_b, double cn) const {
    switch (model) {
      case CollapseModel::none: return false;
      case CollapseModel::tc: return now - last_a < tc_s || now - last_b < tc_s;
      case CollapseModel::normal_speed: return cn < min_normal_speed_m_s;
    }
    return false;
  }
};

}  // namespace riser
