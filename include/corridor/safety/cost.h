// The cost of a plan: the volume of the uncertainty corridor swept by the augmented ellipsoid
// (paper section V.D, equation 20 with its misprint fixed; docs/model.md section 7).
//
// Between two nodes the corridor is a tapered elliptic tube whose cross-section, normal to the
// edge, shrinks or grows linearly from the shadow of one ellipsoid to that of the other; its
// volume is (pi L / 6)(a_A b_B + a_B b_A + 2 (a_A b_A + a_B b_B)), the exact frustum volume.
//
// Thread safety: immutable; may be called concurrently.
#pragma once

#include "corridor/core/types.h"

namespace corridor {

// Semi-axes (major first) of the shadow of the ellipsoid of shape M on the plane normal to `u`.
Vec2 projected_semi_axes(const Mat3& M, const Vec3& u);

// Frustum volume of an elliptic tube of length L whose semi-axes vary linearly from
// (a_A, b_A) to (a_B, b_B).
double frustum_volume(double length, const Vec2& axes_a, const Vec2& axes_b);

// The cost objective: an extension point. Contract: edge_cost >= 0; heuristic admissible and
// consistent with respect to edge_cost (never above the cost of any path to the goal, and
// h(x) <= edge_cost(x, y) + h(y) for every edge); edge_cost non-decreasing in each shape in the
// Loewner order (M_b' >= M_b implies edge_cost(a, M_a, b, M_b') >= edge_cost(a, M_a, b, M_b)),
// which lets the planner skip an edge when even the cost ending in S cannot improve a label.
class CostObjective {
 public:
  virtual ~CostObjective() = default;
  virtual double edge_cost(const Vec3& a, const Mat3& M_a, const Vec3& b,
                           const Mat3& M_b) const = 0;
  virtual double heuristic(const Vec3& x, const Vec3& goal) const = 0;
};

// Tube volume (m^3) with the heuristic pi s_1 s_2 |x - goal|, s_1 <= s_2 the two smallest
// semi-axes of the safety ellipsoid S (every shadow of an augmented ellipsoid contains S's
// smallest cross-section).
class TubeVolumeCost final : public CostObjective {
 public:
  explicit TubeVolumeCost(const Vec3& safety_distance);
  double edge_cost(const Vec3& a, const Mat3& M_a, const Vec3& b, const Mat3& M_b) const override;
  double heuristic(const Vec3& x, const Vec3& goal) const override;
  double smallest_cross_section() const { return smallest_cross_section_; }  // m^2

 private:
  double smallest_cross_section_ = 0.0;
};

}  // namespace corridor
