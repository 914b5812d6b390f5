#pragma once
// What the contacts of one particle add up to, summed in the canonical order.

namespace screendem {

struct ContactSum {
  double fx = 0.0, fy = 0.0, fz = 0.0;  // N
  double tx = 0.0, ty = 0.0, tz = 0.0;  // N m
  double ex = 0.0, ey = 0.0, ez = 0.0;  // contact-edge correction, N (second half-kick only)
  bool runaway = false;                 // an overlap above half the smaller radius
};

}  // namespace screendem
