#include "brdfkit/montecarlo/special.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "brdfkit/core/erfinv.hpp"

namespace brdfkit::montecarlo {
namespace {

constexpr double kEps = 1e-16;
constexpr double kTiny = 1e-300;

double gamma_series(double a, double x) {
  double sum = 1.0 / a, term = sum, ap = a;
  for (int n = 0; n < 100000; ++n) {
    ap += 1;
    term *= x / ap;
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double gamma_cf(double a, double x) {  // Q(a, x)
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

double beta_cf(double a, double b, double x) {
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m < 100000; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) break;
  }
  return h;
}

}  // namespace

double gamma_p(double a, double x) {
  if (!(a > 0) || !(x >= 0)) throw std::invalid_argument("gamma_p: need a > 0, x >= 0");
  if (x == 0) return 0;
  return x < a + 1 ? gamma_series(a, x) : 1 - gamma_cf(a, x);
}

double gamma_q(double a, double x) {
  if (!(a > 0) || !(x >= 0)) throw std::invalid_argument("gamma_q: need a > 0, x >= 0");
  if (x == 0) return 1;
  return x < a + 1 ? 1 - gamma_series(a, x) : gamma_cf(a, x);
}

double chi2_p_value(double statistic, double dof) {
  return gamma_q(dof / 2, statistic / 2);
}

double incomplete_beta(double a, double b, double x) {
  if (!(x >= 0 && x <= 1)) throw std::invalid_argument("incomplete_beta: x outside [0, 1]");
  if (x == 0 || x == 1) return x;
  const double lbt =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double bt = std::exp(lbt);
  if (x < (a + 1) / (a + b + 2)) return bt * beta_cf(a, b, x) / a;
  return 1 - bt * beta_cf(b, a, 1 - x) / b;
}

double student_t_two_sided_p(double t, double nu) {
  if (!(nu > 0) || std::isnan(t)) throw std::invalid_argument("student_t_two_sided_p: need nu > 0");
  if (std::isinf(t)) return 0;
  return incomplete_beta(nu / 2, 0.5, nu / (nu + t * t));
}

double student_t_quantile(double p, double nu) {
  if (!(p > 0.5 && p < 1) || !(nu > 0))
    throw std::invalid_argument("student_t_quantile: need 0.5 < p < 1, nu > 0");
  // P(T <= t) = 1 - I_{nu/(nu+t^2)}(nu/2, 1/2) / 2 for t >= 0; bisection on the upper tail.
  const double tail = 1 - p;
  double lo = 0, hi = 1;
  auto upper = [&](double t) { return 0.5 * student_t_two_sided_p(t, nu); };
  while (upper(hi) > tail) hi *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (upper(mid) > tail ? lo : hi) = mid;
    if (hi - lo < 1e-12 * hi) break;
  }
  return 0.5 * (lo + hi);
}

double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("normal_quantile: p outside (0, 1)");
  return std::sqrt(2.0) * core::erfinv(2 * p - 1);
}

double sidak(double alpha, int m) {
  if (m < 1) return alpha;
  return -std::expm1(std::log1p(-alpha) / m);
}

}  // namespace brdfkit::montecarlo
