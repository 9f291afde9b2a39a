// Image-based BRDF measurement end to end: export -> raster -> measure -> fit -> compare.
// A sphere of known material is rendered (the generated GLSL, on llvmpipe) under a directional
// light at six angles from the camera; the G-buffer gives (wi, wo) per pixel; the samples are fit
// with the fitting module; the parameters must come back.
#include <gtest/gtest.h>

#include <rapidcheck.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/layout.hpp"
#include "brdfkit/gl/context.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/montecarlo/special.hpp"
#include "brdfkit/render/analysis.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "gl_required.hpp"
#include "sanitized.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::render;

measured::Table photograph(const Material& m) {
  Scene s;
  s.name = "sphere_measure";
  s.camera.position = {0, 0, 6};
  s.camera.target = {0, 0, 0};
  s.camera.fov_y_deg = 24;
  s.camera.width = s.camera.height = 160;
  s.materials.emplace("m", m);
  Object ball;
  ball.material = "m";
  s.objects = {ball};
  Light l;
  l.type = Light::Type::directional;
  l.intensity = Rgb<double>(3);
  l.shadows = false;
  s.lights = {l};
  return sphere_samples(s, 6);  // light-camera angle 10 .. 150 degrees, as the CLI's --sweep 6
}

class ClosedLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ctx_ = gl::GlContext::create(gl::GlContext::Api::gl45_core, &why);
    BRDFKIT_REQUIRE_CONTEXT(ctx_, why);
  }
  std::unique_ptr<gl::GlContext> ctx_;
};

// Stated tolerance of the recovery: 2% relative on alpha, kd, ks and eta.
constexpr double kTol = 0.02;

// photograph -> fit, from a template of the truth's structure with the parameters `moved` sets
template <class Move>
fit::FitResult fit_from_images(const Material& truth, Move&& moved, std::size_t* count = nullptr) {
  const measured::Table samples = photograph(truth);
  if (count) *count = samples.samples.size();
  Material templ = truth;
  moved(templ.params);
  return fit::fit(samples, templ, fit::FitOptions{});
}

TEST_F(ClosedLoop, RedPlasticSphereParametersAreRecovered) {
  const Material truth =
      load_material(std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" / "red_plastic.json");
  std::size_t count = 0;
  const fit::FitResult r = fit_from_images(
      truth,
      [](MaterialParams<double>& t) {
        t.alpha_x = t.alpha_y = 0.5;
        t.kd = Rgb<double>(0.3);
        t.ks = Rgb<double>(0.3);
        t.eta = Rgb<double>(1.3);
      },
      &count);
  ASSERT_GT(count, 20000u);
  const auto& p = r.material.params;
  std::printf(
      "recovered alpha %.5f (true %.3f), kd %.4f %.4f %.4f, ks %.4f, eta %.4f; rel RMSE %.2e, %zu "
      "samples\n",
      p.alpha_x, truth.params.alpha_x, p.kd.x, p.kd.y, p.kd.z, p.ks.x, p.eta.x, r.metrics.rel_rmse,
      count);
  EXPECT_NEAR(p.alpha_x, truth.params.alpha_x, kTol * truth.params.alpha_x);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(p.kd[c], truth.params.kd[c], kTol * truth.params.kd[c] + 1e-3) << c;
    EXPECT_NEAR(p.ks[c], truth.params.ks[c], kTol * truth.params.ks[c]) << c;
  }
  EXPECT_NEAR(p.eta.x, truth.params.eta.x, kTol * truth.params.eta.x);
  EXPECT_EQ(r.quality, "good");
}

// A conductor the fitted model can represent (one eta, k for all channels, coloured ks): every
// parameter comes back, eta and k included.
TEST_F(ClosedLoop, GreyConductorParametersAreRecovered) {
  const Material truth =
      parse_material(R"({"name":"grey_metal","model":"cook_torrance","distribution":"beckmann",
    "alpha":0.25,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":1.2,"k":3.0},"kd":0,"ks":[0.9,0.8,0.6]})",
                     "grey_metal.json");
  const fit::FitResult r = fit_from_images(truth, [](MaterialParams<double>& t) {
    t.alpha_x = t.alpha_y = 0.1;
    t.ks = Rgb<double>(0.5);
    t.eta = Rgb<double>(0.5);
    t.k = Rgb<double>(2.0);
  });
  const auto& p = r.material.params;
  std::printf("grey metal: alpha %.5f, ks %.4f %.4f %.4f, eta %.4f, k %.4f; rel RMSE %.2e\n",
              p.alpha_x, p.ks.x, p.ks.y, p.ks.z, p.eta.x, p.k.x, r.metrics.rel_rmse);
  EXPECT_NEAR(p.alpha_x, truth.params.alpha_x, kTol * truth.params.alpha_x);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(p.ks[c], truth.params.ks[c], kTol * truth.params.ks[c]) << c;
  EXPECT_NEAR(p.eta.x, truth.params.eta.x, kTol * truth.params.eta.x);
  EXPECT_NEAR(p.k.x, truth.params.k.x, kTol * truth.params.k.x);
  EXPECT_EQ(r.quality, "good");
}

// Gold has a different n, k per channel, which the fitted model (Fresnel parameters shared by
// the channels) cannot represent: ks absorbs the colour, eta and k are not gold's, but alpha
// comes back and the fit explains the image to 2%.
TEST_F(ClosedLoop, GoldOutsideTheSharedFresnelModelStillRecoversAlpha) {
  const Material truth = load_material(std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" /
                                       "gold_beckmann_smith.json");
  const fit::FitResult r =
      fit_from_images(truth, [](MaterialParams<double>& t) { t.alpha_x = t.alpha_y = 0.1; });
  const auto& p = r.material.params;
  std::printf("gold: alpha %.5f (true %.4f), ks %.4f, rel RMSE %.2e\n", p.alpha_x,
              truth.params.alpha_x, p.ks.x, r.metrics.rel_rmse);
  EXPECT_NEAR(p.alpha_x, truth.params.alpha_x, kTol * truth.params.alpha_x);
  EXPECT_LT(r.metrics.rel_rmse, 0.02);
}

// ---- The sphere method at the settings a user picks (issue 38, part 1) ----
//
// Every recorded sample must be the material's f at the sample's own (wi, wo), and every pixel
// of the material is either recorded or counted under one reason. Tolerance per sample and
// channel, from its causes alone: the shader computes wi and wo in float from the same float
// position and normal the G-buffer keeps, so each of the six local direction components is off
// by up to K = 16 float ulps (normalize, the light vector, the frame), which moves f by
// sum_j max_s |f(x + s K ulp(x_j) e_j) - f(x)| (evaluated in double at this pair); and f itself
// comes out of ~100 float operations (BRDF, E = I / d^2, the float colour target, our division):
// R u = 128 x 2^-24 relative. An occluded pixel recorded as 0, a light below the horizon, a
// wrong irradiance or a PCF-darkened pixel is off by far more. Where D's exponential underflows
// in float (below FLT_MIN) the shader's f is 0 while the double f is not: at most FLT_MIN times
// the factors D and f divide it by afterwards, 1 / (pi alpha_x alpha_y cos^4 theta_h cos_i cos_o)
// (the smallest alpha of the material's lobes; ks F <= 1), doubled because the shader may flush
// an intermediate product at FLT_MIN as well (measured: recorded 0 against f up to 0.99999 of the
// undoubled floor, where exp() is the first to underflow).
constexpr double kUlps = 16, kRu = 128.0 / 16777216.0;

double underflow_floor(const Material& m, const Vec3<double>& wi, const Vec3<double>& wo) {
  double a2 = 1;
  auto lobe = [&](const MaterialParams<double>& p) {
    if (p.model == Model::cook_torrance) a2 = std::min(a2, p.alpha_x * p.alpha_y);
  };
  lobe(m.params);
  for (const auto& l : m.lobes) lobe(l);
  const Vec3<double> h = glm::normalize(wi + wo);
  return 2 * std::numeric_limits<float>::min() /
         (M_PI * a2 * std::pow(h.z, 4) * std::max(wi.z, 1e-9) * std::max(wo.z, 1e-9));
}

double float_ulp(double x) {
  const float f = static_cast<float>(x);
  return double(std::nextafter(f, std::numeric_limits<float>::infinity())) - double(f);
}

// The largest |recorded - true| / tolerance over the samples, and where.
double worst_sample_ratio(const Material& m, const measured::Table& t, std::string& where) {
  double worst = 0;
  for (const auto& smp : t.samples) {
    const Rgb<double> truth = eval_material(m, smp.wi, smp.wo);
    double d[3], bound[3];
    bool cheap = true;
    for (int c = 0; c < 3; ++c) {
      d[c] = std::abs(smp.value[c] - truth[c]);
      bound[c] = kRu * std::abs(truth[c]) + underflow_floor(m, smp.wi, smp.wo);
      cheap = cheap && d[c] <= bound[c];
    }
    if (cheap && worst >= 1) continue;
    if (!cheap) {  // the pair's float condition, as the GL parity test derives it
      double x[6] = {smp.wi.x, smp.wi.y, smp.wi.z, smp.wo.x, smp.wo.y, smp.wo.z};
      for (int j = 0; j < 6; ++j) {
        Rgb<double> most(0);
        for (double sgn : {-1.0, 1.0}) {
          double y[6];
          std::copy(x, x + 6, y);
          y[j] += sgn * kUlps * float_ulp(x[j]);
          const Rgb<double> g =
              eval_material(m, Vec3<double>(y[0], y[1], y[2]), Vec3<double>(y[3], y[4], y[5]));
          for (int c = 0; c < 3; ++c) most[c] = std::max(most[c], std::abs(g[c] - truth[c]));
        }
        for (int c = 0; c < 3; ++c) bound[c] += most[c];
      }
    }
    for (int c = 0; c < 3; ++c) {
      const double r = std::isfinite(d[c]) ? d[c] / bound[c] : INFINITY;
      if (r > worst) {
        worst = r;
        std::ostringstream o;
        o << "theta_i " << std::acos(smp.wi.z) * 180 / M_PI << " theta_o "
          << std::acos(smp.wo.z) * 180 / M_PI << " channel " << c << ": recorded " << smp.value[c]
          << ", f " << truth[c];
        where = o.str();
      }
    }
  }
  return worst;
}

std::vector<std::filesystem::path> builtin_material_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(
           std::filesystem::path(BRDFKIT_DATA_DIR) / "materials"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

struct SphereSettings {
  std::filesystem::path material;
  int sweep = 1, width = 320;
  bool floor = true;
  double light_elevation_deg = 50, light_azimuth_deg = 45, light_distance = 4;
  std::string str() const {
    std::ostringstream o;
    o << material.filename().string() << ", --sweep " << sweep << ", " << width << " x "
      << width * 3 / 4 << (floor ? ", with the floor" : ", no floor") << ", light at elevation "
      << light_elevation_deg << " deg, azimuth " << light_azimuth_deg << " deg, distance "
      << light_distance;
    return o.str();
  }
};

// sphere_point as `brdfkit render sphere_point --material M --width W --height H --sweep N`
// makes it (the floor gets the material too), the light moved, the floor taken out or not.
Scene sphere_scene(const SphereSettings& k, Material& m) {
  Scene s = builtin_scene("sphere_point");
  m = load_material(k.material);
  replace_materials(s, m);
  if (!k.floor) s.objects.resize(1);
  s.camera.width = k.width;
  s.camera.height = k.width * 3 / 4;
  const double el = k.light_elevation_deg * M_PI / 180, az = k.light_azimuth_deg * M_PI / 180;
  s.lights[0].position =
      s.objects[0].center +
      Vec3<double>(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az)) *
          k.light_distance;
  return s;
}

rc::Gen<SphereSettings> sphere_settings(int max_width, int max_sweep) {
  const auto files = builtin_material_files();
  return rc::gen::exec([files, max_width, max_sweep] {
    SphereSettings k;
    k.material = files[*rc::gen::inRange<std::size_t>(0, files.size())];
    k.sweep = *rc::gen::inRange(1, max_sweep + 1);
    k.width = *rc::gen::inRange(160, max_width + 1);
    k.floor = *rc::gen::arbitrary<bool>();
    k.light_elevation_deg = *rc::gen::inRange(15, 86);
    k.light_azimuth_deg = *rc::gen::inRange(0, 360);
    k.light_distance = *rc::gen::inRange(3, 9);
    return k;
  });
}

// Runs the property over `cases` random settings from a fixed seed (no shrinking: each case
// renders up to 16 images).
void check_sphere_method(int cases, std::uint64_t seed, int max_width, int max_sweep) {
  rc::detail::TestParams params;
  params.seed = seed;
  params.maxSuccess = cases;
  params.disableShrinking = true;
  const auto result = rc::detail::checkTestable(
      [&] {
        const SphereSettings k = *sphere_settings(max_width, max_sweep);
        Material m;
        const Scene s = sphere_scene(k, m);
        SampleRejections why;
        const measured::Table t = sphere_samples(s, k.sweep, 0, &why);
        RC_ASSERT(why.recorded == t.samples.size());
        RC_ASSERT(why.recorded + why.shadowed + why.grazing_i + why.grazing_o == why.pixels);
        RC_ASSERT(why.recorded > 0u);
        std::string where;
        const double worst = worst_sample_ratio(m, t, where);
        std::printf(
            "  %s: %zu samples (%zu shadowed, %zu light below 0.05, %zu view below), "
            "worst error / tolerance %.5g\n",
            k.str().c_str(), why.recorded, why.shadowed, why.grazing_i, why.grazing_o, worst);
        RC_LOG() << k.str() << ": worst " << worst << " at " << where;
        RC_ASSERT(worst <= 1.0);
      },
      rc::detail::TestMetadata{}, params);
  std::ostringstream msg;
  rc::detail::printResultMessage(result, msg);
  EXPECT_TRUE(result.template is<rc::detail::SuccessResult>()) << msg.str();
}

// The loop closed at random settings (issue 38, part 1). The samples of sphere_settings() with a
// camera's noise (1%, log-normal, as `render --samples-out --noise 0.01` adds it) fitted from a
// template of the truth's structure with alpha 1.5x off, as `brdfkit fit` fits them. A fit may
// say it is underdetermined (a metal's ks, eta and k per channel seen at one or two light
// positions, where theta_d barely varies; the CLI exits 1): counted. Otherwise it must not grade
// itself poor (the template has the truth's structure), and every free parameter not held at a
// bound, and whose sigma the fit calls an
// error bar (SigmaDrift), must be within z sigma of the truth (sigma the fit's own, z from
// Sidak at 0.01 over every parameter of every case). A parameter held at a bound where the
// truth is not is counted as flagged (the CLI warns), and so is one whose sigma the fit calls
// no error bar. At least a third of the cases must reach the sigma comparison.
// What it found, and what was fixed (seed 3811, 40 cases: 34 compared, 6 underdetermined):
// - The first cases were all drawn from the low ends of the ranges (rapidcheck's size ramp):
//   the draws are now at full size.
// - brushed_aluminium_ggx at --sweep 2, 316 x 237, graded itself good with eta_b 0.520 +- 0.015
//   against 0.686 (10 sigma): a sigma that is no error bar, which the fit now says (the test
//   of that case below).
// - A sharp lobe without a diffuse term (notes_pi_denominator, copper_v_cavity) graded itself
//   poor: data 0 or 1e-28 in the tail against a model of 1e-33 (kd held at 0) or 1e-6 (kd 3.6e-6,
//   which the log1p loss cannot see) counted as factors of e^616 against a floor of 1% of a median
//   that lay in the tail. The grade's floor is now at least 1e-3 of the mean (fit.hpp, Metrics).
// - glass_gaussian at --sweep 3, 245 x 183 (the 25th case) recovers every parameter within
//   sigma and grades itself fair (RMS log ratio 0.378): the log loss cannot see the fitted kd,
//   4.6e-6 +- 2.3e-6 against 0, which the grade's floor (2.7e-6, 1e-3 of the mean) counts over
//   the whole tail, where the data are 1e-22. A fair grade of a fit within its sigmas is a
//   false alarm of the grade, not a wrong answer: the property asks for the sigmas, and counts
//   the fair grades; a poor one fails it.
// The noise's seed from the settings, so that a failing case reruns as it failed.
std::uint64_t noise_seed(const SphereSettings& k) {
  return static_cast<std::uint64_t>(k.sweep * 1000003 + k.width * 101 + k.light_elevation_deg * 7 +
                                    k.light_azimuth_deg * 13 + k.light_distance +
                                    (k.floor ? 5 : 0));
}

// Whether the fit says the parameter's sigma is no error bar (fit.hpp, SigmaDrift).
bool drifts(const fit::FitResult& r, const std::string& name) {
  return std::any_of(r.sigma_drift.begin(), r.sigma_drift.end(), [&](const fit::SigmaDrift& d) {
    return d.parameter == name && d.factor > fit::FitResult::kSigmaDriftLimit;
  });
}

// One known case of the property above (its fit from a template with alpha 1.5x off, on its
// samples with 1% noise of the seed given): every free parameter whose sigma the fit calls an
// error bar is within z of it. Returns the largest |fit - true| / sigma among those it calls
// no error bar (the mutant "every sigma is an error bar" fails where that is above z).
double expect_case_within_sigma(const SphereSettings& k, std::uint64_t seed, double z) {
  Material m;
  const Scene s = sphere_scene(k, m);
  measured::Table t = sphere_samples(s, k.sweep);
  measured::add_noise(t, 0.01, seed);
  Material templ = m;
  templ.params.alpha_x *= 1.5, templ.params.alpha_y *= 1.5;
  const fit::FitResult r = fit::fit(t, templ, fit::FitOptions{});
  EXPECT_EQ(r.quality, "good") << r.underdetermined;
  const std::vector<double> want = fit::pack(lobes_of(m)), got = fit::pack(lobes_of(r.material));
  const std::vector<bool> free = fit::free_parameters(lobes_of(m));
  int compared = 0, no_error_bar = 0;
  double worst_flagged = 0;
  for (std::size_t j = 0; j < want.size(); ++j) {
    const std::string name = fit::parameter_name(static_cast<int>(j));
    if (!free[j] || !r.sigma.contains(name)) continue;
    const double d = std::abs(got[j] - want[j]) / r.sigma[name].get<double>();
    if (drifts(r, name)) {
      ++no_error_bar;
      worst_flagged = std::max(worst_flagged, d);
      continue;
    }
    ++compared;
    EXPECT_LE(d, z) << name << " " << got[j] << " +- " << r.sigma[name].get<double>() << " (true "
                    << want[j] << ")";
  }
  std::printf(
      "%d parameters compared within %.3g sigma; %d whose sigma is no error bar, the farthest "
      "%.3g sigma from the truth: %s\n",
      compared, z, no_error_bar, worst_flagged,
      fit::describe_drift(lobes_of(m), r.sigma_drift).c_str());
  EXPECT_GT(compared, 0);
  return worst_flagged;
}

// family_cases: the cases of every seed the caller runs, for Sidak's family (0: these).
void check_sphere_fit(int cases, std::uint64_t seed, int max_width, int max_sweep,
                      int family_cases = 0) {
  rc::detail::TestParams params;
  params.seed = seed;
  params.maxSuccess = cases;
  params.disableShrinking = true;
  int runs = 0, underdetermined = 0, compared = 0, held_off_truth = 0, fair = 0;
  int compared_parameters = 0, no_error_bar = 0;
  const auto result = rc::detail::checkTestable(
      [&] {
        // at rapidcheck's full size from the first case: its size ramp (0 up to 100 over the
        // cases) draws the first cases from the low ends of every range (the first material
        // files, sweep 1 or 2, 160-wide images, the light low)
        const SphereSettings k = *rc::gen::resize(100, sphere_settings(max_width, max_sweep));
        ++runs;
        Material m;
        const Scene s = sphere_scene(k, m);
        measured::Table t = sphere_samples(s, k.sweep);
        measured::add_noise(t, 0.01, noise_seed(k));
        Material templ = m;
        templ.params.alpha_x *= 1.5, templ.params.alpha_y *= 1.5;
        for (MaterialParams<double>& l : templ.lobes) l.alpha_x *= 1.5, l.alpha_y *= 1.5;
        const fit::FitResult r = fit::fit(t, templ, fit::FitOptions{});
        if (r.quality == "underdetermined") {
          ++underdetermined;
          std::printf("  %s: %zu samples, underdetermined: %s\n", k.str().c_str(), t.samples.size(),
                      r.underdetermined.c_str());
          return;
        }
        const fit::Structure lobes = lobes_of(m);
        const std::vector<double> want = fit::pack(lobes), got = fit::pack(lobes_of(r.material));
        const std::vector<bool> free = fit::free_parameters(lobes);
        RC_LOG() << k.str() << ": graded " << r.quality;
        RC_ASSERT(r.quality == std::string("good") || r.quality == std::string("fair"));
        fair += r.quality == "fair";
        bool flagged = false;
        for (const fit::AtBound& b : r.at_bound) {
          // alpha's slots hold log alpha; AtBound gives alpha itself
          const double truth = b.parameter.rfind("log_", 0) == 0
                                   ? std::exp(want[static_cast<std::size_t>(b.slot)])
                                   : want[static_cast<std::size_t>(b.slot)];
          flagged = flagged || std::abs(truth - b.limit) > 1e-9 * std::max(1.0, std::abs(b.limit));
        }
        if (flagged) {
          ++held_off_truth;
          return;
        }
        const int comparisons = (family_cases > 0 ? family_cases : cases) *
                                static_cast<int>(fit::parameter_names().size());
        const double z = montecarlo::normal_quantile(1 - montecarlo::sidak(0.01, comparisons) / 2);
        double worst = 0;
        std::string where = "none compared";
        for (std::size_t j = 0; j < want.size(); ++j) {
          if (!free[j]) continue;
          const std::string name = fit::parameter_name(static_cast<int>(j));
          if (std::any_of(r.at_bound.begin(), r.at_bound.end(),
                          [&](const fit::AtBound& b) { return b.parameter == name; }))
            continue;
          RC_ASSERT(r.sigma.contains(name));
          if (drifts(r, name)) {  // the fit says so (the CLI warns): counted
            ++no_error_bar;
            continue;
          }
          ++compared_parameters;
          const double sigma = r.sigma[name].get<double>();
          RC_ASSERT(std::isfinite(sigma) && sigma > 0);
          const double d = std::abs(got[j] - want[j]) / sigma;
          if (d > worst) {
            worst = d;
            std::ostringstream o;
            o << name << " " << got[j] << " +- " << sigma << " (true " << want[j] << ")";
            where = o.str();
          }
        }
        std::printf(
            "  %s: %zu samples, graded %s, %zu held at a bound, largest |fit - true| / sigma "
            "%.3g (z %.3g) at %s\n",
            k.str().c_str(), t.samples.size(), r.quality.c_str(), r.at_bound.size(), worst, z,
            where.c_str());
        RC_LOG() << k.str() << ": " << where;
        if (where != "none compared") ++compared;  // a case whose every sigma was flagged: not
        RC_ASSERT(worst <= z);
      },
      rc::detail::TestMetadata{}, params);
  std::ostringstream msg;
  rc::detail::printResultMessage(result, msg);
  EXPECT_TRUE(result.template is<rc::detail::SuccessResult>()) << msg.str();
  std::printf(
      "%d cases: %d compared within sigma (%d of all cases graded fair), %d underdetermined, %d "
      "held at a bound off the truth; %d parameters compared, %d whose sigma is no error bar\n",
      runs, compared, fair, underdetermined, held_off_truth, compared_parameters, no_error_bar);
  EXPECT_GE(3 * compared, runs) << compared << " of " << runs << " reached the comparison";
}

// quick: a few fixed cases at the smaller sizes
TEST_F(ClosedLoop, SphereMethodFitRecoversEveryParameterWithinSigmaAtRandomSettings) {
  // Seeds whose draws reach every branch: cases compared within sigma, sigmas the fit calls no
  // error bar, and (Release) an underdetermined fit and a parameter held at a bound. Most draws
  // of a metal at a few light positions compare nothing (underdetermined, or every conductor
  // sigma flagged), and the property needs a third of its cases compared. The sanitizer job:
  // two cases to 240 x 180 and --sweep 3 (2 compared, 11 parameters, 5 flagged); Release: four
  // to 320 x 240 and --sweep 6 (2 compared, 21 parameters, 2 flagged).
  if (test_support::kSanitized)
    check_sphere_fit(2, 3821, 240, 3);
  else
    check_sphere_fit(4, 3816, 320, 6);
}

// wide: 40 cases at each of three seeds, sizes to 1280 x 960, sweeps to 16 (ctest -L wide)
TEST_F(ClosedLoop, DISABLED_WideSphereMethodFitRecoversEveryParameterWithinSigma) {
  for (const std::uint64_t seed : {3811u, 1u, 2u}) check_sphere_fit(40, seed, 1280, 16, 120);
}

// The brushed-aluminium case below: brushed_aluminium_ggx at --sweep 2, 316 x 237, with the floor,
// the light at elevation 21, azimuth 39, distance 4.
SphereSettings brushed_two_lights() {
  SphereSettings k;
  k.material = std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" / "brushed_aluminium_ggx.json";
  k.sweep = 2;
  k.width = 316;
  k.light_elevation_deg = 21, k.light_azimuth_deg = 39, k.light_distance = 4;
  return k;
}

// The two cases the property met where the fit's sigma was no error bar (issue 38, part 1).
// brushed_aluminium_ggx at --sweep 2, 316 x 237, the light at elevation 21, azimuth 39,
// distance 4: it grades itself good, yet eta_b is 0.520 +- 0.015 against 0.686, 10 of its
// sigmas off, and eta_r, eta_g 8 and 7 (the fit from the truth goes there too; the noiseless
// fit is exact). Over 30 noise seeds of this case 7 fits put a conductor parameter 3.9 to 24
// sigmas off, always eta and k low with ks 1.3 to 1.9 sigma high: ks F is fixed over the few
// theta_d two light positions show, eta and k per channel only along a curved valley, where
// the sigma at the optimum says little of the distance to the truth. The fit now says so
// (SigmaDrift: J^T J formed again 2 sigma away along the profiles changes eta's and k's sigmas
// 4-6x, the limit is 3x; the CLI warns and marks them). Every other sigma must hold, and the
// flagged ones must include the one that is off: without the flag this case fails.
TEST_F(ClosedLoop, BrushedAluminiumGgxAtTwoLightPositionsSaysWhichSigmasAreNoErrorBars) {
  const SphereSettings k = brushed_two_lights();
  EXPECT_GT(expect_case_within_sigma(k, 2032585, 4.29), 4.29);
}

// wide (ctest -L wide): the brushed-aluminium case above over 30 noise seeds, the README's
// measurement of the flag: of the parameters more than 3 of their sigmas from the truth, how
// many the fit calls no error bar (measured: all but one, eta_b at 5.97 sigma, 2.96x).
TEST_F(ClosedLoop, DISABLED_WideBrushedAluminiumGgxNoiseDrawsFlagWhatIsOff) {
  const SphereSettings k = brushed_two_lights();
  Material m;
  const Scene s = sphere_scene(k, m);
  const measured::Table clean = sphere_samples(s, k.sweep);
  const std::vector<double> want = fit::pack(lobes_of(m));
  const std::vector<bool> free = fit::free_parameters(lobes_of(m));
  int off = 0, flagged = 0, compared = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    measured::Table t = clean;
    measured::add_noise(t, 0.01, seed);
    Material templ = m;
    templ.params.alpha_x *= 1.5, templ.params.alpha_y *= 1.5;
    const fit::FitResult r = fit::fit(t, templ, fit::FitOptions{});
    const std::vector<double> got = fit::pack(lobes_of(r.material));
    for (std::size_t j = 0; j < want.size(); ++j) {
      const std::string name = fit::parameter_name(static_cast<int>(j));
      if (!free[j] || !r.sigma.contains(name)) continue;
      ++compared;
      const double d = std::abs(got[j] - want[j]) / r.sigma[name].get<double>();
      if (d <= 3) continue;
      ++off;
      flagged += drifts(r, name);
      if (!drifts(r, name))
        std::printf("  seed %d: %s %.3g sigma off, not flagged\n", static_cast<int>(seed),
                    name.c_str(), d);
    }
  }
  std::printf("30 noise draws, %d parameters: %d more than 3 sigma off, %d of them flagged\n",
              compared, off, flagged);
  EXPECT_GT(off, 0);            // the case has teeth: without the flag it fails
  EXPECT_GE(flagged, off - 1);  // the measured miss: one
}

// copper_v_cavity at --sweep 4, 252 x 189, no floor, the light at elevation 84, azimuth 23,
// distance 3 (the quick property met it at seed 3812): k_r 2.948 +- 0.045 against 3.136, 4.2
// of its sigmas (the property's z is 3.75), with the light near the normal. The fit calls the
// sigmas of ks, eta and k no error bars (J^T J singular or 25-500x changed 2 sigma away).
TEST_F(ClosedLoop, CopperVCavityWithTheLightOverheadSaysWhichSigmasAreNoErrorBars) {
  SphereSettings k;
  k.material = std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" / "copper_v_cavity.json";
  k.sweep = 4;
  k.width = 252;
  k.floor = false;
  k.light_elevation_deg = 84, k.light_azimuth_deg = 23, k.light_distance = 3;
  EXPECT_GT(expect_case_within_sigma(k, noise_seed(k), 3.75), 3.75);
}

// quick: a few fixed cases at the smaller sizes (llvmpipe renders every image)
TEST_F(ClosedLoop, SphereMethodRecordsOnlyKnownSamplesAtRandomSettings) {
  check_sphere_method(4, 38, 480, 8);
}

// wide: sizes to 1280 x 960, sweeps to 16 (ctest -L wide)
TEST_F(ClosedLoop, DISABLED_WideSphereMethodRecordsOnlyKnownSamples) {
  check_sphere_method(40, 3801, 1280, 16);
}

}  // namespace
