// A grain's sums while the CPU backend's force loop adds up its contacts (cpu_forces.cpp).
#pragma once

#include "core/physics/hd.h"

namespace sg {

struct ContactSums {
  Vec3<double> force{0, 0, 0}, torque{0, 0, 0};  // N, N m
  int contacts = 0;
};

}  // namespace sg
