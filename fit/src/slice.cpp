#include "brdfkit/fit/slice.hpp"

#include <cmath>

#include "brdfkit/measured/merl.hpp"

namespace brdfkit::fit {

namespace {
// pixel (x, y)'s directions; false below the horizon (those pixels stay 0 and invalid)
bool pixel(const Slice& s, int x, int y, Vec3<double>& wi, Vec3<double>& wo) {
  const double u = (x + 0.5) / s.width;
  const double theta_h = u * u * 0.5 * core::kPi, theta_d = (y + 0.5) / s.height * 0.5 * core::kPi;
  measured::from_half_diff(theta_h, theta_d, s.phi_d, wi, wo);
  return wi.z > 0 && wo.z > 0;
}
}  // namespace

Slice data_slice(const Lookup& data, double phi_d) {
  Slice s;
  s.phi_d = phi_d;
  const std::size_t n = static_cast<std::size_t>(s.width * s.height);
  s.data.assign(n, Rgb<double>(0));
  s.model.assign(n, Rgb<double>(0));
  s.valid.assign(n, false);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Vec3<double> wi, wo;
      if (!pixel(s, x, y, wi, wo)) continue;
      const std::size_t i = static_cast<std::size_t>(y * s.width + x);
      Rgb<double> f;
      if (data(wi, wo, f)) {
        s.data[i] = f;
        s.valid[i] = true;
      }
    }
  return s;
}

void fill_model(Slice& s, const Material& model) {
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Vec3<double> wi, wo;
      if (pixel(s, x, y, wi, wo))
        s.model[static_cast<std::size_t>(y * s.width + x)] = eval_material(model, wi, wo);
    }
}

Slice residual_slice(const Lookup& data, const Material& model, double phi_d) {
  Slice s = data_slice(data, phi_d);
  fill_model(s, model);
  return s;
}

Lookup nearest_lookup(const measured::Table& t, double max_deg) {
  const double c = std::cos(max_deg * core::kPi / 180);
  return [&t, c](const Vec3<double>& wi, const Vec3<double>& wo, Rgb<double>& f) {
    double best = -1;
    std::size_t at = 0;
    for (std::size_t k = 0; k < t.samples.size(); ++k) {
      const auto& s = t.samples[k];
      if (!s.valid) continue;
      const double a = s.wi.x * wi.x + s.wi.y * wi.y + s.wi.z * wi.z,
                   b = s.wo.x * wo.x + s.wo.y * wo.y + s.wo.z * wo.z;
      if (a < c || b < c) continue;
      if (a + b > best) best = a + b, at = k;
    }
    if (best < 0) return false;
    f = t.f(at);
    return true;
  };
}

}  // namespace brdfkit::fit
