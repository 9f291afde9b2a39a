#include "brdfkit/montecarlo/random.hpp"

#include "owen_lanes.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>

namespace brdfkit::montecarlo {

std::string to_string(PointSet p) {
  switch (p) {
    case PointSet::random:
      return "random";
    case PointSet::stratified:
      return "stratified";
    default:
      return "sobol_owen";
  }
}

PointSet point_set_from_string(const std::string& s) {
  if (s == "random") return PointSet::random;
  if (s == "stratified") return PointSet::stratified;
  if (s == "sobol_owen" || s == "sobol") return PointSet::sobol_owen;
  throw std::invalid_argument("unknown point set \"" + s + "\" (random | stratified | sobol_owen)");
}

namespace {

// Both Sobol dimensions in Gray-code order: point i differs from point i-1 by one direction
// number, the one of i's lowest set bit.
void sobol_gray(std::vector<std::uint32_t>& a, std::vector<std::uint32_t>& b) {
  std::uint32_t v0[32], v1[32];
  for (int k = 0; k < 32; ++k) {
    v0[k] = 1u << (31 - k);
    v1[k] = k == 0 ? 1u << 31 : v1[k - 1] ^ (v1[k - 1] >> 1);
  }
  std::uint32_t x = 0, y = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i) {
      const int c = std::countr_zero(static_cast<std::uint32_t>(i));
      x ^= v0[c];
      y ^= v1[c];
    }
    a[i] = x;
    b[i] = y;
  }
}

// owen_scramble() of every value of x (owen_lanes.cpp)
void owen_scramble_all(std::vector<std::uint32_t>& x, std::uint32_t seed) {
  std::vector<std::uint32_t> out(x.size());
  detail::owen_scramble_lanes(x.data(), out.data(), x.size(), seed);
  x.swap(out);
}

}  // namespace

std::vector<Vec2<double>> generate_points(PointSet kind, std::size_t n, std::uint64_t seed) {
  std::vector<Vec2<double>> pts(n);
  constexpr double k32 = 0x1.0p-32;
  switch (kind) {
    case PointSet::random: {
      Pcg32 rng(derive_seed(seed, 1));
      for (auto& p : pts) p = rng.next_2d();
      break;
    }
    case PointSet::stratified: {
      // the most nearly square factorisation a x b = n
      std::size_t a = static_cast<std::size_t>(std::sqrt(static_cast<double>(n)));
      while (a > 1 && n % a) --a;
      if (a == 0) a = 1;
      const std::size_t b = n / a;
      Pcg32 rng(derive_seed(seed, 2));
      for (std::size_t i = 0; i < a; ++i)
        for (std::size_t j = 0; j < b; ++j) {
          const Vec2<double> u = rng.next_2d();
          pts[i * b + j] = {(static_cast<double>(i) + u.x) / static_cast<double>(a),
                            (static_cast<double>(j) + u.y) / static_cast<double>(b)};
        }
      break;
    }
    case PointSet::sobol_owen: {
      const std::uint64_t h = derive_seed(seed, 3);
      std::vector<std::uint32_t> a(n), b(n);
      sobol_gray(a, b);
      owen_scramble_all(a, static_cast<std::uint32_t>(h));
      owen_scramble_all(b, static_cast<std::uint32_t>(h >> 32));
      for (std::size_t i = 0; i < n; ++i) pts[i] = {a[i] * k32, b[i] * k32};
      break;
    }
  }
  return pts;
}

}  // namespace brdfkit::montecarlo
