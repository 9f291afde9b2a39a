#include "brdfkit/render/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/matrix.hpp>
#include <limits>
#include <stdexcept>

#include "brdfkit/brdf/cook_torrance.hpp"
#include "brdfkit/core/format.hpp"
#include "brdfkit/core/parallel.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "brdfkit/render/shading.hpp"

namespace brdfkit::render {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(
      std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

/// A term's JSON spelling as a name in a sentence: "schlick" -> "Schlick".
std::string capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

}  // namespace

std::string ImageError::summary() const {
  char b[512];
  std::snprintf(b, sizeof b,
                "interior %zu px: rel RMS %.2e, pixel error p50 %.2e p95 %.2e p99 %.2e max %.2e; "
                "silhouette %zu px (coverage differs on %zu), shadow edge %zu px; rel RMS incl. "
                "shadow edges %.2e, all pixels %.2e",
                interior, rel_rms, p50, p95, p99, max, silhouette, coverage_mismatch, shadow_edge,
                rel_rms_with_shadow_edges, rel_rms_all);
  return b;
}

std::vector<double> pixel_errors(const RenderBuffers& a, const RenderBuffers& b) {
  const int w = b.color.width, h = b.color.height;
  if (a.color.width != w || a.color.height != h)
    throw std::invalid_argument("images of different sizes");
  std::vector<double> lum;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      lum.push_back(*std::max_element(b.color.at(x, y), b.color.at(x, y) + 3));
  const double floor = 1e-3 * std::max(percentile(lum, 0.99), 1e-30);
  std::vector<double> out;
  out.reserve(lum.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double dmax = 0, rmax = 0;
      for (int k = 0; k < 3; ++k) {
        dmax = std::max(dmax, std::abs(double(a.color.at(x, y)[k]) - b.color.at(x, y)[k]));
        rmax = std::max(rmax, double(b.color.at(x, y)[k]));
      }
      const bool covered = a.position.at(x, y)[3] > 0 || b.position.at(x, y)[3] > 0;
      out.push_back(covered ? dmax / (rmax + floor) : std::nan(""));
    }
  return out;
}

ImageError compare_images(const RenderBuffers& a, const RenderBuffers& b, int radius) {
  const int w = b.color.width, h = b.color.height;
  if (a.color.width != w || a.color.height != h)
    throw std::invalid_argument("images of different sizes");
  ImageError e;
  e.pixels = static_cast<std::size_t>(w) * h;
  auto obj = [](const RenderBuffers& r, int x, int y) { return r.position.at(x, y)[3]; };
  const std::vector<double> pe = pixel_errors(a, b);
  std::vector<double> errs;
  double num = 0, den = 0, num_s = 0, den_s = 0, num_a = 0, den_a = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool ca = obj(a, x, y) > 0, cb = obj(b, x, y) > 0;
      e.covered += cb;
      e.coverage_mismatch += ca != cb;
      bool silhouette = false, shadow_edge = false;
      for (int dy = -1; dy <= 1 && !silhouette; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
          if (obj(a, xx, yy) != obj(a, x, y) || obj(b, xx, yy) != obj(b, x, y) ||
              obj(a, xx, yy) != obj(b, xx, yy))
            silhouette = true;
        }
      if (!b.visibility.empty() && cb)
        for (int dy = -radius; dy <= radius && !shadow_edge; ++dy)
          for (int dx = -radius; dx <= radius; ++dx) {
            const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
            if (obj(b, xx, yy) > 0 && b.visibility.at(xx, yy)[0] != b.visibility.at(x, y)[0]) {
              shadow_edge = true;
              break;
            }
          }
      double d2 = 0, r2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double d = double(a.color.at(x, y)[k]) - b.color.at(x, y)[k];
        d2 += d * d;
        r2 += double(b.color.at(x, y)[k]) * b.color.at(x, y)[k];
      }
      num_a += d2;
      den_a += r2;
      if (silhouette) {
        ++e.silhouette;
        continue;
      }
      num_s += d2;
      den_s += r2;
      if (shadow_edge) {
        ++e.shadow_edge;
        continue;
      }
      if (!(ca && cb)) continue;
      ++e.interior;
      num += d2;
      den += r2;
      errs.push_back(pe[static_cast<std::size_t>(y) * w + x]);
    }
  e.rel_rms = den > 0 ? std::sqrt(num / den) : 0;
  e.rel_rms_with_shadow_edges = den_s > 0 ? std::sqrt(num_s / den_s) : 0;
  e.rel_rms_all = den_a > 0 ? std::sqrt(num_a / den_a) : 0;
  e.p50 = percentile(errs, 0.5);
  e.p95 = percentile(errs, 0.95);
  e.p99 = percentile(errs, 0.99);
  e.max = errs.empty() ? 0 : *std::max_element(errs.begin(), errs.end());
  return e;
}

std::vector<ShadingPoint> shading_points(const Scene& s, const RenderBuffers& g, int stride) {
  std::vector<ShadingPoint> out;
  const int w = g.position.width, h = g.position.height;
  for (int y = 0; y < h; y += stride)
    for (int x = 0; x < w; x += stride) {
      const float* p = g.position.at(x, y);
      if (!(p[3] > 0)) continue;
      ShadingPoint sp;
      sp.material = static_cast<int>(std::lround(g.normal.at(x, y)[3]));
      sp.x = x, sp.y = y;
      sp.object = static_cast<int>(std::lround(p[3])) - 1;
      const float* n = g.normal.at(x, y);
      const float* t = g.tangent.at(x, y);
      sp.frame = make_frame({n[0], n[1], n[2]}, {t[0], t[1], t[2]});
      sp.p = {p[0], p[1], p[2]};
      sp.wo = glm::normalize(s.camera.position - sp.p);
      out.push_back(sp);
    }
  return out;
}

std::string SampleRejections::summary() const {
  return std::to_string(recorded) + " of " + std::to_string(pixels) +
         " pixels of the material "
         "recorded; rejected: " +
         std::to_string(shadowed) +
         " where the light is occluded (an exact shadow ray from the pixel's point), " +
         std::to_string(grazing_i) + " with cos theta_i below " + core::format_number(min_cos, 3) +
         " (the light at or below the horizon), " + std::to_string(grazing_o) +
         " with cos theta_o below it";
}

measured::Table image_samples(const Scene& s, const RenderBuffers& img, int material,
                              double min_cos, SampleRejections* why) {
  if (s.lights.size() != 1 || s.environment)
    throw std::invalid_argument(
        "BRDF samples from an image need a scene with exactly one light and no environment");
  if (!(s.lights[0].intensity.x > 0 && s.lights[0].intensity.y > 0 && s.lights[0].intensity.z > 0))
    throw std::invalid_argument(
        "BRDF samples from an image need a light with positive intensity in every channel");
  if (s.lights[0].shadows)
    throw std::invalid_argument(
        "BRDF samples from an image need an image rendered with the light's shadows off (the "
        "shadow map's filtering darkens lit pixels near a shadow's edge by an unknown amount); "
        "the occluded pixels are then found by exact shadow rays and left out (sphere_samples "
        "does both)");
  measured::Table t;
  t.source = "image of " + s.name;
  t.format = "csv";
  t.description = "BRDF samples from a rendered image (sphere method): f = L / (E cos theta_i)";
  t.colour = "linear sRGB";
  SampleRejections r;
  r.min_cos = min_cos;
  std::vector<measured::Sample> candidates;
  std::vector<Vec3<double>> points;
  std::vector<int> objects;
  for (int y = 0; y < img.color.height; ++y)
    for (int x = 0; x < img.color.width; ++x) {
      const float* p = img.position.at(x, y);
      if (!(p[3] > 0) || std::lround(img.normal.at(x, y)[3]) != material) continue;
      ++r.pixels;
      const float* n = img.normal.at(x, y);
      const float* tg = img.tangent.at(x, y);
      const Frame f = make_frame({n[0], n[1], n[2]}, {tg[0], tg[1], tg[2]});
      const Vec3<double> pos(p[0], p[1], p[2]);
      Vec3<double> wi;
      Rgb<double> e;
      light_at(s.lights[0], pos, wi, e);
      measured::Sample smp;
      smp.wi = f.to_local(wi);
      smp.wo = f.to_local(glm::normalize(s.camera.position - pos));
      if (smp.wi.z < min_cos) {
        ++r.grazing_i;
        continue;
      }
      if (smp.wo.z < min_cos) {
        ++r.grazing_o;
        continue;
      }
      const float* c = img.color.at(x, y);
      smp.value = Rgb<double>(c[0], c[1], c[2]) / (e * smp.wi.z);
      candidates.push_back(smp);
      points.push_back(pos);
      objects.push_back(static_cast<int>(std::lround(p[3])) - 1);
    }
  const std::vector<unsigned char> lit = light_visible(s, 0, points, objects);
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (lit[i])
      t.samples.push_back(candidates[i]);
    else
      ++r.shadowed;
  r.recorded = t.samples.size();
  if (why) *why = r;
  return t;
}

namespace {

// Range per channel of the texels a bilinear lookup at uv may read: the 2 x 2 of sample_bilinear's
// rules and their neighbours, since a GPU that rounds uv differently can step into the next row
// or column where uv sits on a texel centre (measured: two pixels of material_grid at 1280 x 960
// whose v sat on a row's centre next to the sun's disc).
Rgb<double> bilinear_spread(const Image& img, const Vec2<double>& uv) {
  const double x = uv.x * img.width - 0.5, y = uv.y * img.height - 0.5;
  const long fx = static_cast<long>(std::floor(x)), fy = static_cast<long>(std::floor(y));
  auto wrap = [&](long i) { return static_cast<int>(((i % img.width) + img.width) % img.width); };
  auto clampy = [&](long j) { return static_cast<int>(std::clamp<long>(j, 0, img.height - 1)); };
  Rgb<double> lo(INFINITY), hi(-INFINITY);
  for (long dy = -1; dy < 3; ++dy)
    for (long dx = -1; dx < 3; ++dx) {
      const float* p = img.at(wrap(fx + dx), clampy(fy + dy));
      for (int k = 0; k < 3; ++k)
        lo[k] = std::min(lo[k], double(p[k])), hi[k] = std::max(hi[k], double(p[k]));
    }
  return hi - lo;
}

// Half the angular step of a sphere's tessellation (0 for other objects): how far a facet's
// normal can be from the interpolated one, and what its chord's sagitta follows from.
double facet_half_step(const Object& o) {
  if (o.type != Object::Type::sphere) return 0;
  return core::kPi / (2 * std::min(o.segments_phi / 2, o.segments_theta));
}

}  // namespace

std::string PixelCheck::summary() const {
  char b[512];
  std::snprintf(b, sizeof b,
                "%zu covered pixels against the C++ shading at the raster's own geometry: worst "
                "%.3g of its tolerance, %zu over; %zu within a shadow map's filter reach of a "
                "shadow edge; tessellation (facets against the exact surface) up to %.3g "
                "relative",
                pixels, worst, over, shadow_edge, tessellation);
  return std::string(b) + (where.empty() ? "" : "; worst at " + where);
}

namespace {

// The pixel check's constants: a float's relative rounding (128 ulps of 1), the float
// directions' error (16 ulps of a unit vector's component), and the environment's filtering.
constexpr double kRu = 128.0 / 16777216.0, kUlps = 16, kFilter = 1.0 / 128;
constexpr double kUnitUlp = 1.0 / 16777216.0;  // ulp(1) / 2: a unit vector's components

// The shadow map's view of one point (shadow_states): the light-space depths below which it is
// shadowed for sure (lo) and at or above which it is lit for sure (hi), and a point on the ray
// through the centre of each texel the shader reads there, appended to taps; false where the
// point is outside the map, which the shader calls lit.
bool map_taps(const Scene& s, const Light& light, const ShadingPoint& q, const glm::dmat4& vp,
              const glm::dmat4& inv, double extent, int pcf_r, double guard, double& lo, double& hi,
              std::vector<Vec3<double>>& taps) {
  const int res = s.shadow.resolution;
  Vec3<double> wi;
  Rgb<double> e;
  light_at(light, q.p, wi, e);
  const bool point = light.type == Light::Type::point;
  const double dp =
      point ? glm::length(q.p - light.position) : glm::dot(q.p, glm::normalize(light.direction));
  // the shader takes theta_i from the facet, which is off the interpolated normal by up to
  // half a tessellation step: the bias lies between its values at theta_i -+ that step
  const Object* ob = q.object >= 0 ? &s.objects[static_cast<std::size_t>(q.object)] : nullptr;
  const double step = ob ? facet_half_step(*ob) : 0.0;
  const double theta = std::acos(std::clamp(glm::dot(q.frame.n, wi), -1.0, 1.0));
  auto tan_of = [](double th) {
    const double ci = std::max(std::cos(std::clamp(th, 0.0, core::kPi / 2)), 1e-4);
    return std::min(std::sqrt(std::max(1 - ci * ci, 0.0)) / ci, 20.0);
  };
  // the shader's bias texel: per unit distance x the distance (point), as the map stores it
  const double bt = extent * (point ? dp : 1.0) / res;
  auto bias_at = [&](double th) {
    return bt * (s.shadow.bias + s.shadow.slope_bias * (pcf_r + 0.5) * tan_of(th));
  };
  const double margin = 0.5 * s.shadow.bias * bt;
  lo = dp - bias_at(theta + step) - margin;  // below: shadowed for sure
  hi = dp - bias_at(theta - step) + margin;  // at or above: lit for sure
  // the texels the shader reads: its own (both, near a boundary) and r around, clamped
  const glm::dvec4 c = vp * glm::dvec4(q.p, 1.0);
  const double u = (c.x / c.w * 0.5 + 0.5) * res, v = (c.y / c.w * 0.5 + 0.5) * res;
  if (!(c.w > 0) || !(u >= 0 && u <= res && v >= 0 && v <= res))
    return false;  // outside the map: the shader calls it lit
  const int u0 = std::max(int(std::floor(u - guard)) - pcf_r, 0);
  const int u1 = std::min(int(std::floor(u + guard)) + pcf_r, res - 1);
  const int v0 = std::max(int(std::floor(v - guard)) - pcf_r, 0);
  const int v1 = std::min(int(std::floor(v + guard)) + pcf_r, res - 1);
  const double zn = c.z / c.w;
  for (int a = u0; a <= u1; ++a)
    for (int b = v0; b <= v1; ++b) {
      // a point on the ray through the texel's centre, where the map was rasterized
      const glm::dvec4 w =
          inv * glm::dvec4(2 * (a + 0.5) / res - 1, 2 * (b + 0.5) / res - 1, zn, 1.0);
      taps.push_back(Vec3<double>(w) / w.w);
    }
  return true;
}

// Per point i and light l (index i * nl + l): whether the light reaches it (visible) and whether
// the shadow map's filter may give another answer there (edge).
// The shadow map, as the shader reads it: at the point p (light-space depth d_p) it takes the
// (2 r + 1)^2 texels around p's own, r the PCF radius, clamped to the map, and counts those
// whose stored depth (the first surface the light's ray through the texel's centre meets) is
// >= d_p - bias, bias = texel (b + s (r + 1/2) tan theta_i). The check takes those very texels
// from the map's view-projection (both texels where p lies within float rounding of a texel
// boundary) and casts the exact ray through each centre. A pixel is exact when every such
// ray gives the answer p's exact visibility gives, with a margin of half the constant bias
// (b texel / 2: the shader takes theta_i from the facet, this from the interpolated normal)
// and m, the depth by which the tessellation's facets can move a surface (a sphere's sagitta
// over the cosine of the light's incidence), and no ray passes a sphere nearer its rim than
// its facets reach (the raster's sphere may miss that ray). Elsewhere it may be lit anything
// from 0 to 1.
void shadow_states(const Scene& s, const RenderBuffers& img, const std::vector<ShadingPoint>& px,
                   std::vector<unsigned char>& visible, std::vector<unsigned char>& edge) {
  const std::size_t n = px.size(), nl = s.lights.size();
  const int pcf_r = (s.shadow.pcf - 1) / 2;
  const double sagitta = [&] {
    double m = 0;
    for (const auto& o : s.objects)
      if (o.type == Object::Type::sphere)
        m = std::max(m, o.radius * (1 - std::cos(facet_half_step(o))));
    return m;
  }();
  const double chord = [&] {
    double m = 0;
    for (const auto& o : s.objects)
      if (o.type == Object::Type::sphere) m = std::max(m, std::sqrt(2 * o.radius * sagitta));
    return m;
  }();
  std::vector<int> own(n);
  std::vector<Vec3<double>> points(n);
  for (std::size_t i = 0; i < n; ++i) own[i] = px[i].object, points[i] = px[i].p;
  for (std::size_t l = 0; l < nl; ++l) {
    const Light& light = s.lights[l];
    if (!light.shadows) continue;
    const std::vector<unsigned char> lit = light_visible(s, l, points, own);
    const double extent = l < img.shadow_texel.size() ? img.shadow_texel[l] : 0;
    const glm::dmat4 vp =
        l < img.shadow_view_projection.size() ? img.shadow_view_projection[l] : glm::dmat4(1);
    const glm::dmat4 inv = glm::inverse(vp);
    const int res = s.shadow.resolution;
    // how far (in texels) float arithmetic can move the shader's uv * res: a point this close to a
    // texel boundary takes the taps of both texels
    const double guard = 1e-3 + 5e-6 * res;
    std::vector<Vec3<double>> taps;
    std::vector<std::size_t> first(n + 1, 0);
    std::vector<unsigned char> outside(n, 0);
    std::vector<double> lo(n), hi(n);
    for (std::size_t i = 0; i < n; ++i) {
      first[i] = taps.size();
      visible[i * nl + l] = lit[i];
      outside[i] = !map_taps(s, light, px[i], vp, inv, extent, pcf_r, guard, lo[i], hi[i], taps);
    }
    first[n] = taps.size();
    std::vector<double> cos_hit;
    std::vector<unsigned char> grazing;
    const std::vector<double> depth = first_surface_depth(s, l, taps, &cos_hit, &grazing);
    for (std::size_t i = 0; i < n; ++i) {
      bool sure = outside[i] ? lit[i] != 0 : true;
      for (std::size_t k = first[i]; k < first[i + 1] && sure; ++k) {
        // the facets' depth error where this tap's ray meets a sphere: the sagitta over the
        // cosine there, at most sqrt(2 R sagitta) (a chord against its arc along a tangent ray)
        const double mk = std::min(sagitta / std::max(cos_hit[k], 1e-9), chord);
        const double d = depth[k];
        sure = !grazing[k] && (lit[i] ? d >= hi[i] + mk : d < lo[i] - mk);
      }
      edge[i * nl + l] = !sure;
    }
  }
}

// One light's term at a pixel: its local direction, irradiance and f cos times it.
struct LightTerm {
  Vec3<double> wi_l;
  Rgb<double> e, value;
};

// How much the pixel's shading can move when its directions are floats (kUlps of a unit
// vector's component each way, per component) and, with an environment, its mirror direction.
Rgb<double> float_sensitivity(const Scene& s, const ShadingTables& t, const ShadingPoint& q,
                              const Material& m, const std::vector<LightTerm>& terms,
                              const Vec3<double>& wo_l, const Rgb<double>& env) {
  Rgb<double> sens(0);
  for (const LightTerm& tm : terms) {
    const double x[6] = {tm.wi_l.x, tm.wi_l.y, tm.wi_l.z, wo_l.x, wo_l.y, wo_l.z};
    for (int j = 0; j < 6; ++j) {
      Rgb<double> most(0);
      for (double sg : {-1.0, 1.0}) {
        double y[6];
        std::copy(x, x + 6, y);
        y[j] += sg * kUlps * kUnitUlp;  // a float dot product with a unit vector
        const Vec3<double> a(y[0], y[1], y[2]), b(y[3], y[4], y[5]);
        const Rgb<double> g = eval_material(m, a, b) * std::max(a.z, 0.0) * tm.e;
        for (int c = 0; c < 3; ++c) most[c] = std::max(most[c], std::abs(g[c] - tm.value[c]));
      }
      sens += most;
    }
  }
  if (s.environment)  // the mirror direction from the float wo
    for (int j = 0; j < 3; ++j) {
      Rgb<double> most(0);
      for (double sg : {-1.0, 1.0}) {
        Vec3<double> wo2 = q.wo;
        wo2[j] += sg * kUlps * kUnitUlp;
        const Rgb<double> g = environment_term(s, t, q.material, m, q.frame, wo2);
        for (int c = 0; c < 3; ++c) most[c] = std::max(most[c], std::abs(g[c] - env[c]));
      }
      sens += most;
    }
  return sens;
}

// How far one covered pixel is from the C++ shading at the raster's own geometry, as a ratio to
// its own tolerance (check_pixels): visible and edge hold the point's per-light states
// (shadow_states), m its material.
struct PixelVerdict {
  double ratio = 0;         // |raster - C++| over the tolerance, worst channel
  double tessellation = 0;  // the C++ shading against the exact reference, relative to its peak
  bool edge = false;        // within a shadow map's filter reach of a shadow edge
};
PixelVerdict judge_pixel(const Scene& s, const ShadingTables& t, const RenderBuffers& img,
                         const RenderBuffers* reference, const ShadingPoint& q, const Material& m,
                         const unsigned char* visible, const unsigned char* edge) {
  PixelVerdict v;
  const Vec3<double> wo_l = q.frame.to_local(q.wo);
  Rgb<double> cpu(0), tol(0), mag(0);
  double a2 = 1;
  auto lobe = [&](const MaterialParams<double>& p) {
    if (p.model == Model::cook_torrance) a2 = std::min(a2, p.alpha_x * p.alpha_y);
  };
  lobe(m.params);
  for (const auto& lb : m.lobes) lobe(lb);
  std::vector<LightTerm> terms;
  for (std::size_t l = 0; l < s.lights.size(); ++l) {
    Vec3<double> wi;
    Rgb<double> e;
    light_at(s.lights[l], q.p, wi, e);
    const Vec3<double> wi_l = q.frame.to_local(wi);
    if (wi_l.z <= 0) continue;
    const Rgb<double> L = eval_material(m, wi_l, wo_l) * wi_l.z * e;
    mag += L;
    if (visible[l]) cpu += L;
    if (edge[l]) {
      tol += L;
      v.edge = true;
    }
    terms.push_back({wi_l, e, L});
    const Vec3<double> hv = glm::normalize(wi_l + wo_l);
    tol += e * (2 * std::numeric_limits<float>::min() /
                (core::kPi * a2 * std::pow(std::max(hv.z, 1e-3), 4) * std::max(wo_l.z, 1e-9)));
  }
  const Rgb<double> env = environment_term(s, t, q.material, m, q.frame, q.wo);
  cpu += env;
  mag += env;
  tol += mag * kRu;
  if (s.environment) {
    const double c = glm::dot(q.frame.n, q.wo);
    const Vec3<double> rr = q.frame.n * (2 * c) - q.wo;
    const Rgb<double> spec_a =
        lookup_albedo(t.albedo[static_cast<std::size_t>(q.material)], std::max(c, 0.0));
    tol += (bilinear_spread(s.environment->radiance, latlong_uv(rr)) * spec_a +
            m.params.kd * bilinear_spread(t.irradiance, latlong_uv(q.frame.n))) *
           (kFilter * s.environment->scale);
  }
  const float* rc = img.color.at(q.x, q.y);
  auto ratio = [&](const Rgb<double>& bound) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(double(rc[c]) - cpu[c]);
      worst = std::max(worst, std::isfinite(d) ? d / std::max(bound[c], 1e-300) : INFINITY);
    }
    return worst;
  };
  double wr = ratio(tol);
  // the float directions: the pair's condition, as the GL parity test derives it
  if (wr > 1) wr = ratio(tol + float_sensitivity(s, t, q, m, terms, wo_l, env));
  v.ratio = wr;
  if (reference) {
    const float* ref = reference->color.at(q.x, q.y);
    if (reference->position.at(q.x, q.y)[3] == img.position.at(q.x, q.y)[3]) {
      double peak = 0, d = 0;
      for (int c = 0; c < 3; ++c) {
        peak = std::max(peak, std::abs(double(ref[c])));
        d = std::max(d, std::abs(cpu[c] - ref[c]));
      }
      v.tessellation = peak > 0 ? d / peak : 0;
    }
  }
  return v;
}

}  // namespace

PixelCheck check_pixels(const Scene& s, const ShadingTables& t, const RenderBuffers& img,
                        const RenderBuffers* reference,
                        const std::map<std::string, Material>& emitted) {
  auto material_of = [&](int mi) -> const Material& {
    const std::string& key = t.materials.at(static_cast<std::size_t>(mi));
    const auto it = emitted.find(key);
    return it != emitted.end() ? it->second : s.materials.at(key);
  };
  // the points, and per light their exact visibility and filter-reach state
  const std::vector<ShadingPoint> px = shading_points(s, img, 1);
  const std::size_t n = px.size(), nl = s.lights.size();
  std::vector<unsigned char> visible(n * nl, 1), edge(n * nl, 0);
  shadow_states(s, img, px, visible, edge);
  PixelCheck r;
  r.pixels = n;
  std::vector<double> worst_of(n, 0), tess_of(n, 0);
  std::vector<unsigned char> any_edge(n, 0);
  core::parallel_for(static_cast<int>(n), [&](int ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    const PixelVerdict v = judge_pixel(s, t, img, reference, px[i], material_of(px[i].material),
                                       &visible[i * nl], &edge[i * nl]);
    worst_of[i] = v.ratio;
    tess_of[i] = v.tessellation;
    any_edge[i] = v.edge;
  });
  for (std::size_t i = 0; i < n; ++i) {
    r.shadow_edge += any_edge[i];
    r.over += worst_of[i] > 1;
    r.tessellation = std::max(r.tessellation, tess_of[i]);
    if (worst_of[i] > r.worst || (std::isnan(worst_of[i]) && r.worst < INFINITY)) {
      r.worst = std::isnan(worst_of[i]) ? INFINITY : worst_of[i];
      const float* rc = img.color.at(px[i].x, px[i].y);
      char b[200];
      std::snprintf(b, sizeof b, "pixel (%d, %d): raster (%.6g, %.6g, %.6g)", px[i].x, px[i].y,
                    rc[0], rc[1], rc[2]);
      r.where = b;
    }
  }
  return r;
}

namespace {

// F at normal incidence (cos_d = 1), per channel: the f0 of the Schlick that may replace it
Rgb<double> normal_incidence(const MaterialParams<double>& p) {
  return fresnel_term(p, 1.0, 1.0);
}

}  // namespace

namespace {

// The cheaper forms prune() tries for a material, in order, each through attempt(change, next),
// which takes it into `current` where its error is within the budget: each lobe's cheaper
// Fresnel and Smith form, as entries of the table of terms (brdf/model.hpp) name them, then no
// diffuse term, no further lobe (the last first), and Lambert only.
void try_cheaper_forms(const Material& original, const Material& current,
                       const std::function<void(const std::string&, Material)>& attempt) {
  // lobe l of a material (0: params, then Material::lobes); each lobe's cheaper terms are
  // tried in turn, as entries of the table of terms (brdf/model.hpp) name them
  auto lobe = [](Material& m, std::size_t l) -> MaterialParams<double>& {
    return l == 0 ? m.params : m.lobes[l - 1];
  };
  const std::size_t lobes = original.lobes.size() + 1;
  auto which = [&](std::size_t l) {
    return lobes == 1 ? std::string() : " (lobe " + std::to_string(l + 1) + ")";
  };
  if (original.params.model == Model::cook_torrance) {
    for (std::size_t l = 0; l < lobes; ++l) {
      const MaterialParams<double>& p = l == 0 ? original.params : original.lobes[l - 1];
      if (const FresnelType cheaper = term(p.fresnel).cheaper; cheaper != p.fresnel) {
        // the cheaper entry's parameter 0 is its f0 (model.hpp asserts it), set to F at
        // normal incidence
        Material next = current;
        MaterialParams<double>& q = lobe(next, l);
        q.fresnel = cheaper;
        q.f0 = normal_incidence(p);
        q.schlick_cosine = SchlickCosine::h_dot_wi;
        // "exact dielectric", "exact conductor": the table-backed entries are the exact forms
        attempt((term(p.fresnel).table_backed ? "exact " : "") + to_string(p.fresnel) +
                    " Fresnel -> " + capitalised(to_string(cheaper)) + " (f0 = F(0 degrees))" +
                    which(l),
                next);
      }
      if (term(p.masking).smith && term(p.smith_form).cheaper != p.smith_form &&
          term(p.distribution).rational_lambda) {
        Material next = current;
        lobe(next, l).smith_form = term(p.smith_form).cheaper;
        attempt("exact Smith Lambda -> Walter's rational G1" + which(l), next);
      }
    }
    const MaterialParams<double>& p = original.params;
    if (p.kd.x > 0 || p.kd.y > 0 || p.kd.z > 0) {
      Material next = current;
      next.params.kd = Rgb<double>(0);
      attempt("drop the diffuse term (kd -> 0)", next);
    }
    for (std::size_t l = lobes; l-- > 1;) {  // a further lobe, the last first
      Material next = current;
      next.lobes.erase(next.lobes.begin() + static_cast<std::ptrdiff_t>(l - 1));
      attempt("drop specular lobe " + std::to_string(l + 1), next);
    }
    {
      Material next = current;
      next.params.model = Model::lambert;
      next.lobes.clear();
      attempt(lobes == 1 ? "drop the specular term (Lambert only)"
                         : "drop every specular lobe (Lambert only)",
              next);
    }
  }
}

// One material's pruning (prune): the reference radiance at its points, then each cheaper form
// (try_cheaper_forms) measured against it; the steps appended, the material it comes to returned.
Material prune_material(const Scene& s, const ShadingTables& t, std::size_t mi,
                        const std::vector<ShadingPoint>& points, double max_error,
                        std::vector<PruneStep>& steps) {
  const std::string& key = t.materials[mi];
  const Material& original = s.materials.at(key);
  std::vector<const ShadingPoint*> mine;
  for (const auto& p : points)
    if (p.material == static_cast<int>(mi)) mine.push_back(&p);
  // the reference radiance of every point, and its peak and RMS
  ShadingTables tables = t;
  std::vector<Rgb<double>> ref;
  double peak = 0, sum2 = 0;
  for (const auto* p : mine) {
    ref.push_back(shade(s, t, static_cast<int>(mi), original, p->frame, p->p, p->wo));
    for (int c = 0; c < 3; ++c) {
      peak = std::max(peak, ref.back()[c]);
      sum2 += ref.back()[c] * ref.back()[c];
    }
  }
  const double rms_ref = mine.empty() ? 0 : std::sqrt(sum2 / (3.0 * mine.size()));
  auto measure = [&](const Material& m, double& err, double& rms) {
    if (s.environment) tables.albedo[mi] = specular_albedo_table(m);
    double worst = 0, d2 = 0;
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const Rgb<double> v =
          shade(s, tables, static_cast<int>(mi), m, mine[i]->frame, mine[i]->p, mine[i]->wo);
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(v[c] - ref[i][c]);
        worst = std::max(worst, d);
        d2 += d * d;
      }
    }
    err = peak > 0 ? worst / peak : 0;
    rms = rms_ref > 0 ? std::sqrt(d2 / (3.0 * std::max<std::size_t>(1, mine.size()))) / rms_ref : 0;
  };
  Material current = original;
  auto attempt = [&](const std::string& change, Material next) {
    PruneStep step;
    step.material = key;
    step.change = change;
    measure(next, step.error, step.rms);
    step.accepted = step.error <= max_error;
    if (step.accepted) current = std::move(next);
    steps.push_back(step);
  };
  try_cheaper_forms(original, current, attempt);
  return current;
}

}  // namespace

PruneResult prune(const Scene& s, const ShadingTables& t, const RenderBuffers& g, double max_error,
                  const std::function<void(const std::string&)>& on_material) {
  PruneResult r;
  const auto points = shading_points(s, g, 1);
  r.points = points.size();
  for (std::size_t mi = 0; mi < t.materials.size(); ++mi) {
    const std::string& key = t.materials[mi];
    if (on_material) on_material(key);
    r.materials.emplace(key, prune_material(s, t, mi, points, max_error, r.steps));
  }
  return r;
}

namespace {
// v rotated by t about the unit axis a (Rodrigues).
Vec3<double> rotate(const Vec3<double>& v, const Vec3<double>& a, double t) {
  return v * std::cos(t) + glm::cross(a, v) * std::sin(t) +
         a * (glm::dot(a, v) * (1 - std::cos(t)));
}
}  // namespace

measured::Table sphere_samples(Scene s, int positions, int material, SampleRejections* why,
                               const std::function<void(const std::string&)>& on_step) {
  if (positions < 1) throw std::invalid_argument("sphere_samples: positions must be >= 1");
  if (s.lights.size() != 1 || s.environment)
    throw std::invalid_argument(
        "sphere_samples: the scene must have exactly one light and no environment");
  if (s.objects.empty()) throw std::invalid_argument("sphere_samples: the scene has no object");
  const Vec3<double> c =
      s.objects.front().type == Object::Type::sphere ? s.objects.front().center : s.camera.target;
  const Vec3<double> view = glm::normalize(s.camera.position - c);
  const Vec3<double> axis = glm::normalize(glm::cross(view, s.camera.up));
  // the image is rendered with the light unshadowed, so that a lit pixel has no shadow-map error;
  // image_samples leaves out the pixels an exact shadow ray finds occluded
  s.lights[0].shadows = false;
  const Light base = s.lights[0];
  measured::Table all;
  SampleRejections total;
  for (int k = 0; k < positions; ++k) {
    if (on_step)  // the angle below, in degrees
      on_step(positions > 1 ? "light " + std::to_string(10 + 140 * k / (positions - 1)) +
                                  " deg from the camera"
                            : "the light as given");
    if (positions > 1) {
      // rotating view about axis = view x up by +angle turns it toward up: the light rises over
      // the object (by -angle it went below a floor, which then shadowed the object)
      const double angle = (10 + 140.0 * k / (positions - 1)) * core::kPi / 180;
      const Vec3<double> to_light = rotate(view, axis, angle);
      if (base.type == Light::Type::directional)
        s.lights[0].direction = -to_light;
      else
        s.lights[0].position = c + to_light * glm::length(base.position - c);
    }
    SampleRejections r;
    const measured::Table t = image_samples(
        s, render_raster(s, shading_tables(s), generate_scene_shader(s)), material, 0.05, &r);
    total.pixels += r.pixels, total.recorded += r.recorded, total.shadowed += r.shadowed;
    total.grazing_i += r.grazing_i, total.grazing_o += r.grazing_o, total.min_cos = r.min_cos;
    if (k == 0)
      all = t;
    else
      all.samples.insert(all.samples.end(), t.samples.begin(), t.samples.end());
  }
  all.description += "; " + total.summary();
  if (why) *why = total;
  return all;
}

}  // namespace brdfkit::render
