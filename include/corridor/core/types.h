// Fixed-size linear-algebra types shared by every module.
//
// The planner propagates 6 x 6 covariances (position, velocity) along thousands of edges per
// plan, so every matrix whose size is known at compile time is a fixed-size Eigen type: no heap
// allocation and fully unrolled arithmetic. Units are SI throughout (m, s, rad); the frame is the
// map's, right-handed, z up (docs/model.md, preamble).
#pragma once

#include <Eigen/Core>

namespace corridor {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using RowVec6 = Eigen::Matrix<double, 1, 6>;

// Integer coordinates (i, j, k) of a lattice node, counted from 0 (docs/model.md section 1).
struct NodeIndex {
  int i = 0;
  int j = 0;
  int k = 0;
  friend bool operator==(const NodeIndex&, const NodeIndex&) = default;
};

}  // namespace corridor
