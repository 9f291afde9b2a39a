#include "segment_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace brdfkit::detail {
namespace {

constexpr int kNodes = kMaxDegree + 1;

/// The exact F in double of channel ch at cos_d = c (pd: the float parameters, widened)
double exact_f(const MaterialParams<double>& pd, int ch, double c) {
  return fresnel_channel(pd, ch, c, c);
}

/// Whether every parameter the Fresnel entry reads is inside its table range, in every channel
bool fresnel_params_valid(const MaterialParams<float>& p, int channels) {
  for (const ParamSpec* s : term(p.fresnel).params)
    if (s)
      for (int ch = 0; ch < channels; ++ch)
        if (!s->valid.contains((*p.colour(s->json))[ch])) return false;
  return true;
}

/// What the build needs of Chebyshev's polynomials, per number of nodes n (degree n - 1):
/// power[m][q], the coefficient of x^q in T_m; node[n][j] = cos(pi (j + 1/2) / n) and
/// cosine[n][m][j] = T_m(node[n][j]) (computed once: the cosines were most of a build's time).
struct Chebyshev {
  using Square = std::array<std::array<double, kNodes>, kNodes>;
  Square power{};
  std::array<std::array<double, kNodes>, kNodes + 1> node{};
  std::array<Square, kNodes + 1> cosine{};
  Chebyshev() {
    power[0][0] = 1;
    power[1][1] = 1;
    for (int m = 2; m < kNodes; ++m)  // T_m = 2 x T_(m-1) - T_(m-2)
      for (int q = 0; q < kNodes; ++q)
        power[m][q] = (q > 0 ? 2 * power[m - 1][q - 1] : 0) - power[m - 2][q];
    for (int n = 1; n <= kNodes; ++n)
      for (int j = 0; j < n; ++j) {
        node[n][j] = std::cos(M_PI * (j + 0.5) / n);
        for (int m = 0; m < n; ++m) cosine[n][m][j] = std::cos(m * M_PI * (j + 0.5) / n);
      }
  }
};

/// One segment's polynomial in powers of x: Chebyshev interpolation of f(u) at the nodes
/// x_j = cos(pi (j + 1/2) / n), u = i + (x + 1) / 2.
/// (degree + 1 nodes; the higher powers 0)
template <class F>
std::array<double, kNodes> segment_powers(F f, int i, const Chebyshev& ch, int degree) {
  std::array<double, kNodes> y{}, cheb{}, out{};
  const int nodes = degree + 1;
  for (int j = 0; j < nodes; ++j) y[j] = f(i + (ch.node[nodes][j] + 1) / 2);
  for (int m = 0; m < nodes; ++m) {
    double s = 0;
    for (int j = 0; j < nodes; ++j) s += y[j] * ch.cosine[nodes][m][j];
    cheb[m] = s * (m == 0 ? 1.0 : 2.0) / nodes;
  }
  for (int m = 0; m < nodes; ++m)
    for (int q = 0; q < kNodes; ++q) out[q] += cheb[m] * ch.power[m][q];
  return out;
}

/// The cosine at the Fresnel table's u (the inverse of u = 16 c (3 - c) / 2)
double cosine_of(double u) {
  return std::clamp(1.5 - std::sqrt(std::max(2.25 - u / 8, 0.0)), 0.0, 1.0);
}

/// Whether a and b have the same Fresnel entry and parameters, bit for bit
bool same_key(const MaterialParams<float>& a, const MaterialParams<float>& b) {
  if (a.fresnel != b.fresnel) return false;
  for (const ParamSpec* s : term(a.fresnel).params)
    if (s && std::memcmp(a.colour(s->json), b.colour(s->json), sizeof(Rgb<float>)) != 0)
      return false;
  return true;
}

}  // namespace

float segment_table_at(const SegmentTable& t, int ch, float u) {
  // round to nearest by adding 1.5 2^23 (float spacing 1 there; its low mantissa bits then hold
  // the integer): i is floor(u) or floor(u) - 1, so u - i is in [0, 1]
  const float r = std::fmin(u - 0.5f, float(kSegments - 1)) + 12582912.0f;
  const float fi = r - 12582912.0f;
  const int i = static_cast<int>(fi);
  const float x = std::fma(u - fi, 2.0f, -1.0f);
  float acc = t.coef[ch][t.degree][i];
  for (int m = t.degree - 1; m >= 0; --m) acc = std::fma(acc, x, t.coef[ch][m][i]);
  return acc;
}

float fresnel_table_at(const SegmentTable& t, int ch, float c) {
  c = std::fmin(std::fmax(c, 0.0f), 1.0f);
  return segment_table_at(t, ch, c * std::fma(-8.0f, c, 24.0f));  // 16 c (3 - c) / 2
}

float lambda_table_at(const SegmentTable& t, float a) {
  return segment_table_at(t, 0, std::fmin(a * 4.0f, float(kSegments)));
}

SegmentTable build_fresnel_table(const MaterialParams<float>& p, bool one_f, int degree) {
  SegmentTable t;
  t.channels = one_f ? 1 : 3;
  t.degree = kFresnelDegree;
  t.worst_error = INFINITY;
  if (!term(p.fresnel).table_backed || degree < 0 || degree > kFresnelDegree) return t;
  if (!fresnel_params_valid(p, t.channels)) return t;
  const MaterialParams<double> pd = cast_params<double>(p);
  static const Chebyshev cheb;
  t.worst_error = 0;
  t.usable = true;
  for (int ch = 0; ch < t.channels; ++ch) {
    const auto f = [&](double c) { return exact_f(pd, ch, c); };
    for (int i = 0; i < kSegments; ++i) {
      const std::array<double, kNodes> a =
          segment_powers([&](double u) { return f(cosine_of(u)); }, i, cheb, degree);
      for (int m = 0; m < kNodes; ++m) t.coef[ch][m][i] = static_cast<float>(a[m]);
    }
    // the test: 17 cosines per segment (its ends included) and the nodes, each a float as the
    // batch would see it, the table's float evaluation against the double formula there
    const auto test = [&](float c) {
      const double want = f(c), got = fresnel_table_at(t, ch, c);
      const double e = want > 1e-30 && std::isfinite(got) ? std::abs(got - want) / want : INFINITY;
      t.worst_error = std::max(t.worst_error, e);
    };
    for (int i = 0; i < kSegments; ++i) {
      for (int q = 0; q <= 16; ++q) test(static_cast<float>(cosine_of(i + q / 16.0)));
      for (int j = 0; j <= degree; ++j)
        test(static_cast<float>(cosine_of(i + (cheb.node[degree + 1][j] + 1) / 2)));
    }
  }
  t.usable = t.worst_error <= kFresnelTableTolerance;
  return t;
}

SegmentTable build_beckmann_lambda_table(int degree) {
  static const Chebyshev cheb;
  SegmentTable t;
  t.channels = 1;
  t.degree = kLambdaDegree;
  t.worst_error = INFINITY;
  if (degree < 0 || degree > kLambdaDegree) return t;
  const double sqrt_pi = std::sqrt(M_PI);
  // exp(-a^2) - sqrt(pi) a erfc(a): its cancellation costs < 6 of double's digits on [0, 4]
  const auto g = [&](double a) { return std::exp(-a * a) - sqrt_pi * a * std::erfc(a); };
  for (int i = 0; i < kSegments; ++i) {
    const std::array<double, kNodes> a =
        segment_powers([&](double u) { return g(u / 4); }, i, cheb, degree);
    for (int m = 0; m < kNodes; ++m) t.coef[0][m][i] = static_cast<float>(a[m]);
  }
  t.worst_error = 0;
  const auto test = [&](float a) {
    const double want = g(a), got = lambda_table_at(t, a);
    const double e =
        std::isfinite(got) ? std::abs(got - want) / (want + 2 * sqrt_pi * a) : INFINITY;
    t.worst_error = std::max(t.worst_error, e);
  };
  const double end = kLambdaTableEnd;
  for (int i = 0; i < kSegments; ++i) {
    for (int q = 0; q <= 16; ++q)
      test(static_cast<float>(std::min((i + q / 16.0) / 4, std::nextafter(end, 0.0))));
    for (int j = 0; j < kNodes; ++j)
      test(static_cast<float>((i + (cheb.node[kNodes][j] + 1) / 2) / 4));
  }
  t.usable = t.worst_error <= kLambdaTableTolerance;
  return t;
}

const SegmentTable& beckmann_lambda_table() {
  static const SegmentTable t = build_beckmann_lambda_table();
  return t;
}

const SegmentTable* cached_fresnel_table(const MaterialParams<float>& p, bool one_f) {
  struct Entry {
    bool used = false;
    MaterialParams<float> key;
    bool one_f = false;
    SegmentTable table;
  };
  thread_local std::array<Entry, 4> cache;
  thread_local std::size_t next = 0;
  for (Entry& e : cache)
    if (e.used && e.one_f == one_f && same_key(e.key, p))
      return e.table.usable ? &e.table : nullptr;
  Entry& e = cache[next];
  next = (next + 1) % cache.size();
  e.used = true;
  e.key = p;
  e.one_f = one_f;
  e.table = build_fresnel_table(p, one_f);
  return e.table.usable ? &e.table : nullptr;
}

}  // namespace brdfkit::detail
