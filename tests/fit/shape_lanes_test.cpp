// The fitter's SIMD shapes (fit/src/shape_lanes.cpp: the term bodies on Dual<N>, Jets of
// Highway vectors) against the scalar Jets (specular_shapes() on ceres::Jet), sample by
// sample, value and every derivative, over every combination of the table's entries.
#include "shape_lanes.hpp"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

namespace {

// BRDFKIT_TEST_LANES=AVX2: the fitter's lanes on AVX2 even where the CPU has AVX-512, so that an
// AVX-512 machine tests both (ctest's quick.fit_lanes_on_avx2 runs this file's tests and the
// blocks' that way). Set before any test runs, before the first dispatch.
const char* const kWantedLanes = [] {
  const char* e = std::getenv("BRDFKIT_TEST_LANES");
  if (e && std::strcmp(e, "AVX2") == 0) hwy::DisableTargets(HWY_AVX3 | HWY_AVX3_DL);
  return e;
}();

// The lanes run on the best of the compiled targets that the CPU has, or the one asked for.
TEST(SimdShapes, RunOnTheWantedTarget) {
  const char* name = brdfkit::fit::detail::lanes_target_name();
  std::printf("the fitter's lanes run on %s\n", name);
  const std::int64_t has = hwy::SupportedTargets();
  const char* scalar = std::getenv("BRDFKIT_SCALAR_JACOBIANS");
  const char* expected = (scalar && *scalar && std::strcmp(scalar, "0") != 0) ? "scalar"
                         : (has & HWY_AVX2) == 0                              ? "scalar"
                         : kWantedLanes                                       ? kWantedLanes
                         : (has & HWY_AVX3)                                   ? "AVX3"
                                                                              : "AVX2";
  EXPECT_STREQ(name, expected);
}

using namespace brdfkit;
using namespace brdfkit::fit;
using J = ceres::Jet<double, 4>;
constexpr std::size_t kT = fit::detail::kShapeTile;

// Directions over the whole sphere (a quarter of the pairs have a direction below the horizon:
// invalid, shape 0), plus the special ones: both along the normal (h = n, Lambda's argument
// infinite), mirror pairs, and grazing ones.
Vec3<double> unit(const Vec3<double>& v) {
  return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

std::vector<Prepared> geometry(std::size_t n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  auto dir = [&](double zmin) {
    const double z = zmin + (1 - zmin) * u(rng), r = std::sqrt(1 - z * z),
                 p = 2 * core::kPi * u(rng);
    return Vec3<double>(r * std::cos(p), r * std::sin(p), z);
  };
  measured::Table t;
  for (std::size_t i = 0; i < n; ++i) {
    measured::Sample s;
    s.wi = dir(i % 4 == 0 ? -0.3 : 0.0);
    s.wo = dir(0.0);
    if (i % 17 == 0) s.wi = s.wo = Vec3<double>(0, 0, 1);
    if (i % 13 == 0) s.wo = Vec3<double>(-s.wi.x, -s.wi.y, s.wi.z);
    if (i % 11 == 0) s.wo = unit(Vec3<double>(s.wo.x, s.wo.y, 1e-3));
    s.value = Rgb<double>(0.5);
    s.weight = 1;
    t.samples.push_back(s);
  }
  return prepare(t, Loss::ngan_l2);
}

struct Case {
  MaterialParams<double> p;
  std::string name;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const Distribution d : {Distribution::beckmann, Distribution::gaussian, Distribution::ggx})
    for (const Masking m : {Masking::v_cavity, Masking::smith_separable, Masking::smith_correlated})
      for (const SmithForm s : {SmithForm::exact, SmithForm::rational})
        for (const FresnelType f : {FresnelType::none, FresnelType::dielectric,
                                    FresnelType::conductor, FresnelType::schlick})
          for (const unsigned rgb : {0u, 7u})
            for (const Denominator den : {Denominator::four, Denominator::pi}) {
              if (f == FresnelType::none && rgb) continue;
              MaterialParams<double> p;
              p.distribution = d, p.masking = m, p.smith_form = s, p.fresnel = f;
              p.denominator = den;
              p.schlick_cosine = (rgb && f == FresnelType::schlick) ? SchlickCosine::n_dot_wo
                                                                    : SchlickCosine::h_dot_wi;
              p.alpha_x = 0.31, p.alpha_y = d == Distribution::gaussian ? 0.31 : 0.17;
              p.eta = rgb ? Rgb<double>(0.3, 0.9, 1.6) : Rgb<double>(1.45);
              if (f == FresnelType::conductor && !rgb) p.eta = Rgb<double>(0.4);
              p.k = rgb ? Rgb<double>(3.1, 2.4, 1.9) : Rgb<double>(2.7);
              p.f0 = rgb ? Rgb<double>(0.9, 0.6, 0.3) : Rgb<double>(0.05);
              p.fresnel_rgb = rgb;
              update_derived(p);
              std::ostringstream os;
              os << "D" << int(d) << " G" << int(m) << " S" << int(s) << " F" << int(f) << " rgb"
                 << rgb << " den" << int(den);
              out.push_back({p, os.str()});
            }
  return out;
}

// The Jets' seeds: alpha_x, alpha_y, then the Fresnel parameters (per channel: eta or f0 of
// red and blue, k of green), as the fitter's slots are laid out in kind if not in number.
MaterialParams<J> seeded(const MaterialParams<double>& p) {
  MaterialParams<J> q = cast_params<J>(p);
  q.alpha_x.v[0] = 1, q.alpha_y.v[1] = 1;
  q.eta.x.v[2] = q.f0.x.v[2] = 1;
  q.eta.z.v[3] = q.f0.z.v[3] = 1;
  q.k.y.v[3] = 1;
  if (!p.fresnel_rgb) q.eta.y = q.eta.z = q.eta.x, q.f0.y = q.f0.z = q.f0.x, q.k.x = q.k.z = q.k.y;
  update_derived(q);
  return q;
}

// The two paths differ only in rounding: the same operations in the same order, but AVX2 code
// contracts a * b + c into one FMA and Highway's exp is not glibc's (both within 1 ulp). Each
// quantity is compared to 2^9 ulps (1.1e-13) of the largest magnitude among the sample's value
// and derivatives. The worst case, 4.9e-14, is d F / d eta of a dielectric with eta 0.3 near
// its critical angle, where g = sqrt(eta^2 - 1 + cos^2) -> 0 amplifies rounding; everywhere
// else the differences are a few ulps (the largest is printed). A defect of 1e-12 fails it
// (SimdShapes.SeeASmallDefect).
constexpr double kUlps = 512 * std::numeric_limits<double>::epsilon();

struct Worst {
  double rel = 0;
  std::string where;
};

void compare(const Case& c, const std::vector<Prepared>& s, Worst& worst, double scale_defect,
             int* failures) {
  const MaterialParams<J> pj = seeded(c.p);
  for (std::size_t begin = 0; begin < s.size(); begin += kT) {
    const std::size_t n = std::min(kT, s.size() - begin);
    std::vector<double> shape(3 * kT), ds(3 * 4 * kT), value(3 * kT);
    fit::detail::shapes_lanes<4>(pj, s.data() + begin, n, shape.data(), ds.data());
    fit::detail::shapes_lanes(c.p, s.data() + begin, n, value.data());
    for (std::size_t j = 0; j < n; ++j) {
      J want[3];
      specular_shapes(pj, s[begin + j], want);
      double mag = 0;
      for (int ch = 0; ch < 3; ++ch) {
        mag = std::max(mag, std::abs(want[ch].a));
        for (int k = 0; k < 4; ++k) mag = std::max(mag, std::abs(want[ch].v[k]));
      }
      const double tol = kUlps * mag;
      for (int ch = 0; ch < 3; ++ch) {
        auto check = [&](double got, double w, const char* what, int k) {
          const double err = std::abs(got - w * scale_defect);
          if (mag > 0 && err / mag > worst.rel) {
            worst.rel = err / mag;
            worst.where = c.name + " " + what + std::to_string(k);
          }
          if (!(err <= tol)) {
            if (failures) {
              ++*failures;
              return;
            }
            ADD_FAILURE() << c.name << " sample " << begin + j << " channel " << ch << " " << what
                          << k << ": lanes " << got << ", scalar " << w;
          }
        };
        check(shape[ch * kT + j], want[ch].a, "value", 0);
        check(value[ch * kT + j], want[ch].a, "value without jets", 0);
        for (int k = 0; k < 4; ++k) check(ds[(ch * 4 + k) * kT + j], want[ch].v[k], "d/dslot", k);
      }
    }
  }
}

TEST(SimdShapes, AgreeWithTheScalarJetsOnEveryTableEntry) {
  if (!fit::detail::shapes_lanes_enabled()) GTEST_SKIP() << "this CPU runs the scalar Jets only";
  const std::vector<Prepared> s = geometry(1000);  // 3 full tiles and a partial one
  Worst worst;
  const std::vector<Case> all = cases();
  for (const Case& c : all) compare(c, s, worst, 1.0, nullptr);
  std::printf("%zu cases x %zu samples: largest difference %.2g of the sample's magnitude (%s)\n",
              all.size(), s.size(), worst.rel, worst.where.c_str());
}

// The power of the comparison: a scalar reference off by 1e-12 relative (every value and
// derivative scaled by 1 + 1e-12) fails on nearly every valid sample. A defect this size is
// below anything a derivative rule written wrong would give.
TEST(SimdShapes, SeeASmallDefect) {
  if (!fit::detail::shapes_lanes_enabled()) GTEST_SKIP() << "this CPU runs the scalar Jets only";
  const std::vector<Prepared> s = geometry(256);
  Worst worst;
  int failures = 0;
  const std::vector<Case> all = cases();
  for (const Case& c : {all[0], all[all.size() / 2], all.back()})
    compare(c, s, worst, 1 + 1e-12, &failures);
  EXPECT_GT(failures, 3 * 256) << "of 3 x 256 samples x 3 channels x 6 quantities";
}

}  // namespace

namespace {

// The loss transforms on lanes (the data's in prepare() and the metrics, the model's in the
// blocks) against LossTransform on doubles: log1p within Highway's documented 2 ulp, log within
// 4, cbrt within 4.5 (the lanes' own cbrt is within an ulp, CubeRootWithinAnUlp below; the
// scalar side's glibc cbrt within 3.3); the floors (v < -0.999999 for log1p, v < 1e-36 for cbrt)
// and a tail shorter than a vector included.
TEST(SimdShapes, LossTransformsAgreeWithTheScalarOnes) {
  if (!fit::detail::shapes_lanes_enabled()) GTEST_SKIP() << "this CPU runs the scalar Jets only";
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-40, 5);
  std::vector<double> v(1003);
  for (double& x : v) x = std::pow(10.0, u(rng));
  v[0] = 0, v[1] = -0.5, v[2] = -2, v[3] = 1e-300, v[4] = 1e-40, v[5] = 7.5;
  std::vector<double> out(v.size()), want(v.size());
  const double eps = std::numeric_limits<double>::epsilon();
  for (const Loss loss : {Loss::log, Loss::cube_root}) {
    const LossTransform t{loss};
    fit::detail::transform_lanes(loss, v.data(), out.data(), v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double w = t(v[i]);
      // the scalar cube root is glibc's cbrt (within 3.3 ulp), the lanes' within 1 (below)
      const double ulps = loss == Loss::cube_root ? 4.5 : 2;
      EXPECT_LE(std::abs(out[i] - w), ulps * eps * std::abs(w)) << to_string(loss) << " " << v[i];
    }
  }
  std::vector<double> pos(v.begin() + 3, v.end());
  fit::detail::log_lanes(pos.data(), out.data(), pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i)
    EXPECT_LE(std::abs(out[i] - std::log(pos[i])), 4 * eps * std::abs(std::log(pos[i]))) << pos[i];
}

// A NaN value stays NaN through the lanes' loss transforms, as through the scalar ones (whose
// floor is core::max(v, c) = v < c ? c : v): a NaN model value must reach Ceres as NaN, not as
// the floor's transform. Highway's Max (x86's max instruction) returned the floor: the test's
// mutant.
TEST(SimdShapes, LossTransformsKeepNaN) {
  if (!fit::detail::shapes_lanes_enabled()) GTEST_SKIP() << "this CPU runs the scalar Jets only";
  std::vector<double> v(19, 0.25), out(v.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v[0] = v[5] = v[18] = nan;  // in a full vector and in the padded tail
  for (const Loss loss : {Loss::log, Loss::cube_root}) {
    const LossTransform t{loss};
    ASSERT_TRUE(std::isnan(t(nan))) << to_string(loss);
    fit::detail::transform_lanes(loss, v.data(), out.data(), v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::isnan(v[i]))
        EXPECT_TRUE(std::isnan(out[i])) << to_string(loss) << " lane " << i << ": " << out[i];
      else  // as LossTransformsAgreeWithTheScalarOnes allows
        EXPECT_LE(std::abs(out[i] - t(v[i])),
                  4.5 * std::numeric_limits<double>::epsilon() * std::abs(t(v[i])))
            << to_string(loss) << " lane " << i;
  }
}

// The lanes' cbrt (exp(log / 3), then a Newton step) within an ulp of a long-double cbrt from
// 1e-36 (the cube-root loss's floor) to 1e270, its vectors of ordinary values; glibc's cbrt is
// off by up to 3.3 ulp there (measured on 2e6 values). A vector with a lane beyond that range
// (here the last, padded one: 1e290, 5e285, inf) goes lane by lane through std::cbrt, bit for bit.
// Without the Newton step the lanes are off by up to 320 ulp.
TEST(SimdShapes, CubeRootWithinAnUlp) {
  if (!fit::detail::shapes_lanes_enabled()) GTEST_SKIP() << "this CPU runs the scalar Jets only";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-36, 270);
  std::vector<double> v(4099);
  for (double& x : v) x = std::pow(10.0, u(rng));
  v[0] = 1e-36, v[1] = 1, v[2] = 8, v[3] = 1e270, v[4] = 0.125;
  v[4096] = 1e290, v[4097] = 5e285, v[4098] = INFINITY;
  std::vector<double> out(v.size());
  fit::detail::transform_lanes(Loss::cube_root, v.data(), out.data(), v.size());
  double worst = 0;
  for (std::size_t i = 0; i < 4096; ++i) {
    const long double ref = std::cbrt(static_cast<long double>(v[i]));
    const double ulp =
        std::nextafter(static_cast<double>(ref), INFINITY) - static_cast<double>(ref);
    const double err = static_cast<double>(std::abs(static_cast<long double>(out[i]) - ref)) / ulp;
    EXPECT_LE(err, 1.0) << v[i];
    worst = std::max(worst, std::isfinite(err) ? err : INFINITY);
  }
  for (std::size_t i = 4096; i < v.size(); ++i) EXPECT_EQ(out[i], std::cbrt(v[i])) << v[i];
  std::cout << "worst cbrt error: " << worst << " ulp\n";
}

}  // namespace

namespace {

// The double lanes' erfc (core/lanes-inl.h: one Chebyshev series of erfcx in s = (x - 3) / (x +
// 3), and exp(-x^2) with x^2 split), which the fitter's Smith Lambda and the double batch read,
// against std::erfc on -10 .. 30 in steps of 2.5e-4: within 5 ulp where erfc > 1e-290 (its
// header promises 4.1), to 1e-290 in absolute terms beyond (denormal results), NaN and the
// infinities.
TEST(SimdShapes, ErfcOfDoubleLanesAgreesWithStdErfc) {
  if (!fit::detail::shapes_lanes_enabled()) GTEST_SKIP() << "this CPU runs the scalar Jets only";
  std::vector<double> v;
  for (int k = -40000; k <= 120000; ++k) v.push_back(k * 2.5e-4);  // -10 .. 30
  v.push_back(1e-30), v.push_back(-1e-300);
  const double inf = std::numeric_limits<double>::infinity();
  v.push_back(inf), v.push_back(-inf), v.push_back(std::nan(""));
  std::vector<double> out(v.size());
  fit::detail::erfc_lanes(v.data(), out.data(), v.size());
  const double eps = std::numeric_limits<double>::epsilon();
  double worst = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double want = std::erfc(v[i]);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(out[i])) << v[i];
      continue;
    }
    const double tol = want > 1e-290 ? 5 * eps * want : 1e-290;
    EXPECT_LE(std::abs(out[i] - want), tol) << v[i] << ": " << out[i] << " vs " << want;
    if (want > 1e-290) worst = std::max(worst, std::abs(out[i] - want) / want);
  }
  std::printf("largest relative difference where erfc > 1e-290: %.2f ulp\n", worst / eps);
}

}  // namespace
