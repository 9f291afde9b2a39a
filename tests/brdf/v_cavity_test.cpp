#include "brdfkit/brdf/v_cavity.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace {

using brdfkit::Vec3;

Vec3<double> dir(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

RC_GTEST_PROP(VCavity, EqualsTheCourseNotesFormula, ()) {
  const double ti = *rc::gen::inRange(0, 1570) / 1000.0, to = *rc::gen::inRange(0, 1570) / 1000.0;
  const double pi = *rc::gen::inRange(0, 6283) / 1000.0, po = *rc::gen::inRange(0, 6283) / 1000.0;
  const Vec3<double> L = dir(ti, pi), V = dir(to, po), N(0, 0, 1);
  Vec3<double> H = L + V;
  H /= std::sqrt(H.x * H.x + H.y * H.y + H.z * H.z);
  auto dot = [](const Vec3<double>& a, const Vec3<double>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
  };
  // G = min{1, Gs, Gm}, Gm = 2 (N.H)(N.V) / (V.H), Gs = 2 (N.H)(N.L) / (V.H)
  const double gm = 2 * dot(N, H) * dot(N, V) / dot(V, H);
  const double gs = 2 * dot(N, H) * dot(N, L) / dot(V, H);
  const double notes = std::min({1.0, gs, gm});
  RC_ASSERT(std::abs(brdfkit::v_cavity_g(L, V, H) - notes) <= 1e-14);
}

}  // namespace
