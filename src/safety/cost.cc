#include "corridor/safety/cost.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace corridor {

namespace {

// An orthonormal basis (q1, q2) of the plane normal to the unit vector n, without a square root
// or a branch on the components (Duff et al., "Building an orthonormal basis, revisited", JCGT
// 2017): every edge's cost needs one, for both of its ellipsoids.
struct NormalPlane {
  Vec3 q1;
  Vec3 q2;
};
NormalPlane normal_plane(const Vec3& n) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  return {Vec3(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x()),
          Vec3(b, sign + n.y() * n.y() * a, -n.y())};
}

// The shadow of {L y : |y| <= 1} (L L^T = M) on span(q1, q2) is {Q^T L y}: its shape is Q^T M Q,
// whose eigenvalues are the squared semi-axes.
Vec2 shadow_semi_axes(const Mat3& M, const NormalPlane& plane) {
  const Vec3 m_q1 = M * plane.q1;
  const double p11 = plane.q1.dot(m_q1);
  const double p12 = plane.q2.dot(m_q1);
  const double p22 = plane.q2.dot(M * plane.q2);
  const double mean = 0.5 * (p11 + p22);
  // Not std::hypot: its overflow guard is slow, and these are squared lengths of a covariance.
  const double half_difference = 0.5 * (p11 - p22);
  const double radius = std::sqrt(half_difference * half_difference + p12 * p12);
  return {std::sqrt(std::max(mean + radius, 0.0)), std::sqrt(std::max(mean - radius, 0.0))};
}

}  // namespace

Vec2 projected_semi_axes(const Mat3& M, const Vec3& u) {
  const double norm = u.norm();
  // A zero direction has no normal plane; the horizontal plane (looking down) is as good as any.
  const Vec3 n = norm > 0.0 && std::isfinite(norm) ? Vec3(u / norm) : Vec3::UnitZ();
  return shadow_semi_axes(M, normal_plane(n));
}

double frustum_volume(double length, const Vec2& axes_a, const Vec2& axes_b) {
  // Integral over the length of pi a(s) b(s) with a and b linear in s.
  return std::numbers::pi * length / 6.0 *
         (axes_a.x() * axes_b.y() + axes_b.x() * axes_a.y() +
          2.0 * (axes_a.x() * axes_a.y() + axes_b.x() * axes_b.y()));
}

TubeVolumeCost::TubeVolumeCost(const Vec3& safety_distance) {
  Vec3 s = safety_distance.cwiseAbs();
  std::sort(s.data(), s.data() + 3);
  // By Cauchy interlacing, every shadow of S has semi-axes >= (s_2, s_1) (middle, smallest), and
  // a shape M >= S casts a shadow at least as large: the cheapest tube per metre.
  smallest_cross_section_ = std::numbers::pi * s(0) * s(1);
}

double TubeVolumeCost::edge_cost(const Vec3& a, const Mat3& M_a, const Vec3& b,
                                 const Mat3& M_b) const {
  const Vec3 d = b - a;
  const double length = d.norm();
  if (!(length > 0.0)) return 0.0;
  const NormalPlane plane = normal_plane(d / length);
  return frustum_volume(length, shadow_semi_axes(M_a, plane), shadow_semi_axes(M_b, plane));
}

double TubeVolumeCost::heuristic(const Vec3& x, const Vec3& goal) const {
  return smallest_cross_section_ * (x - goal).norm();
}

}  // namespace corridor
