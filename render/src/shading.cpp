#include "brdfkit/render/shading.hpp"

#include <algorithm>
#include <cmath>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/core/parallel.hpp"
#include "brdfkit/montecarlo/quadrature.hpp"

namespace brdfkit::render {

std::vector<Rgb<double>> specular_albedo_table(const Material& m) {
  std::vector<Rgb<double>> t(kAlbedoTableSize, Rgb<double>(0));
  if (m.params.model != Model::cook_torrance) return t;
  Material spec = m;
  spec.params.kd = Rgb<double>(0);
  const AnalyticBrdf brdf(spec);  // every lobe (Material::lobes) of it
  const int azimuths = brdf.claims_isotropy() ? 1 : 4;
  auto entry = [&](int i) {
    // the last entries sit at grazing; theta_o = 90 degrees itself has zero albedo measure, so
    // take it 0.06 degrees above the horizon
    const double mu = std::max(double(i) / (kAlbedoTableSize - 1), std::cos(core::kPi / 2 - 1e-3));
    Rgb<double> sum(0);
    for (int a = 0; a < azimuths; ++a) {
      const double phi = core::kPi / 4 * a;
      const double s = std::sqrt(std::max(0.0, 1 - mu * mu));
      sum += montecarlo::albedo_quadrature(
                 brdf, Vec3<double>(s * std::cos(phi), s * std::sin(phi), mu), brdf.width())
                 .value;
    }
    t[static_cast<std::size_t>(i)] = sum / double(azimuths);
  };
  core::parallel_for(kAlbedoTableSize, entry);
  return t;
}

Rgb<double> lookup_albedo(const std::vector<Rgb<double>>& table, double cos_o) {
  const double x = std::clamp(cos_o, 0.0, 1.0) * (kAlbedoTableSize - 1);
  const int i = std::min(static_cast<int>(std::floor(x)), kAlbedoTableSize - 2);
  const double f = x - i;
  return table[static_cast<std::size_t>(i)] * (1 - f) + table[static_cast<std::size_t>(i + 1)] * f;
}

Vec2<double> latlong_uv(const Vec3<double>& d) {
  // at the poles u is undefined; both renderers take u = 0.5 there (atan2(0, -0) differs between
  // C and GLSL implementations)
  const bool pole = d.x * d.x + d.z * d.z < 1e-12;
  return {pole ? 0.5 : 0.5 + std::atan2(d.x, -d.z) / (2 * core::kPi),
          std::acos(std::clamp(d.y, -1.0, 1.0)) / core::kPi};
}

Rgb<double> sample_bilinear(const Image& img, const Vec2<double>& uv) {
  const double x = uv.x * img.width - 0.5, y = uv.y * img.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto wrap = [&](long i) { return static_cast<int>(((i % img.width) + img.width) % img.width); };
  auto clampy = [&](long j) { return static_cast<int>(std::clamp<long>(j, 0, img.height - 1)); };
  const int x0 = wrap(static_cast<long>(fx)), x1 = wrap(static_cast<long>(fx) + 1);
  const int y0 = clampy(static_cast<long>(fy)), y1 = clampy(static_cast<long>(fy) + 1);
  Rgb<double> c(0);
  for (int k = 0; k < 3; ++k)
    c[k] = (1 - ty) * ((1 - tx) * img.at(x0, y0)[k] + tx * img.at(x1, y0)[k]) +
           ty * ((1 - tx) * img.at(x0, y1)[k] + tx * img.at(x1, y1)[k]);
  return c;
}

namespace {
Vec3<double> latlong_direction(double u, double v) {
  const double theta = v * core::kPi, phi = (u - 0.5) * 2 * core::kPi;
  return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}
}  // namespace

namespace {
// A box-filtered copy at most max_w wide (the irradiance is smooth: the cosine lobe is 180 degrees
// wide).
Image downsample(const Image& env, int max_w) {
  if (env.width <= max_w) return env;
  const int f = (env.width + max_w - 1) / max_w;
  Image out(env.width / f, std::max(1, env.height / f), 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int k = 0; k < 3; ++k) {
        double sum = 0;
        for (int dy = 0; dy < f; ++dy)
          for (int dx = 0; dx < f; ++dx)
            sum += env.at(x * f + dx, std::min(y * f + dy, env.height - 1))[k];
        out.at(x, y)[k] = static_cast<float>(sum / (f * f));
      }
  return out;
}
}  // namespace

Image irradiance_map(const Image& full_env, int w, int h) {
  const Image env = downsample(full_env, 512);
  std::vector<Vec3<double>> dir(static_cast<std::size_t>(env.width) * env.height);
  std::vector<Rgb<double>> le(dir.size());
  for (int y = 0; y < env.height; ++y) {
    const double theta = (y + 0.5) / env.height * core::kPi;
    const double d_omega = (2 * core::kPi / env.width) * (core::kPi / env.height) * std::sin(theta);
    for (int x = 0; x < env.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * env.width + x;
      dir[i] = latlong_direction((x + 0.5) / env.width, (y + 0.5) / env.height);
      le[i] =
          Rgb<double>(env.at(x, y)[0], env.at(x, y)[1], env.at(x, y)[2]) * (d_omega / core::kPi);
    }
  }
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3<double> n = latlong_direction((x + 0.5) / w, (y + 0.5) / h);
      Rgb<double> e(0);
      for (std::size_t i = 0; i < dir.size(); ++i) e += le[i] * std::max(0.0, glm::dot(n, dir[i]));
      for (int k = 0; k < 3; ++k) out.at(x, y)[k] = static_cast<float>(e[k]);
    }
  return out;
}

std::string material_fingerprint(const Material& m) {
  nlohmann::json j = material_to_json(m);
  j.erase("name");
  j.erase("description");
  j.erase("fit");
  return j.dump();
}

ShadingTables shading_tables(const Scene& s, const std::map<std::string, Material>& overrides) {
  ShadingTables t;
  t.materials = s.used_materials();
  if (s.environment) {
    for (const auto& name : t.materials) {
      const auto it = overrides.find(name);
      const Material& m = it != overrides.end() ? it->second : s.materials.at(name);
      t.albedo.push_back(specular_albedo_table(m));
      t.albedo_of.push_back(material_fingerprint(m));
    }
    t.irradiance = irradiance_map(s.environment->radiance);
  }
  return t;
}

Frame make_frame(const Vec3<double>& n, const Vec3<double>& t) {
  Frame f;
  f.n = glm::normalize(n);
  Vec3<double> tt = t - f.n * glm::dot(f.n, t);
  const double len = glm::length(tt);
  if (!(len > 1e-9)) {
    // any tangent will do where the given one is degenerate (the poles of a sphere)
    tt = std::abs(f.n.x) < 0.9 ? Vec3<double>(1, 0, 0) : Vec3<double>(0, 1, 0);
    tt = tt - f.n * glm::dot(f.n, tt);
  }
  f.t = glm::normalize(tt);
  f.b = glm::cross(f.n, f.t);
  return f;
}

void light_at(const Light& l, const Vec3<double>& p, Vec3<double>& wi, Rgb<double>& e) {
  if (l.type == Light::Type::point) {
    const Vec3<double> d = l.position - p;
    const double d2 = glm::dot(d, d);
    wi = d / std::sqrt(d2);
    e = l.intensity / d2;
  } else {
    wi = -l.direction;
    e = l.intensity;
  }
}

Rgb<double> environment_term(const Scene& s, const ShadingTables& t, int material,
                             const Material& m, const Frame& f, const Vec3<double>& wo) {
  if (!s.environment) return Rgb<double>(0);
  const double c = glm::dot(f.n, wo);
  const Vec3<double> r = f.n * (2 * c) - wo;
  Rgb<double> spec = sample_bilinear(s.environment->radiance, latlong_uv(r)) *
                     lookup_albedo(t.albedo[static_cast<std::size_t>(material)], std::max(c, 0.0));
  const Rgb<double> diff = m.params.kd * sample_bilinear(t.irradiance, latlong_uv(f.n));
  return (spec + diff) * s.environment->scale;
}

}  // namespace brdfkit::render
