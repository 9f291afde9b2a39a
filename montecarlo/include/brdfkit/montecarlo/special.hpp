// Special functions for the statistical checks: incomplete gamma (chi-square p-values),
// incomplete beta (Student-t quantiles), the normal quantile, and Sidak's correction.
#pragma once

namespace brdfkit::montecarlo {

/// Regularised lower incomplete gamma P(a, x) and its complement Q = 1 - P, by the series for
/// x < a + 1 and the continued fraction otherwise (the Legendre continued fraction evaluated
/// with Lentz's method), as in Press et al., "Numerical Recipes", §6.2.
double gamma_p(double a, double x);
double gamma_q(double a, double x);

/// p-value of a chi-square statistic with dof degrees of freedom: Q(dof/2, x/2).
double chi2_p_value(double statistic, double dof);

/// Regularised incomplete beta I_x(a, b) (continued fraction, Numerical Recipes §6.4).
double incomplete_beta(double a, double b, double x);

/// One-sided Student-t quantile: the t with P(T <= t) = p for nu degrees of freedom (p > 0.5).
double student_t_quantile(double p, double nu);

/// Two-sided Student-t tail P(|T| >= |t|) for nu degrees of freedom: I_{nu/(nu+t^2)}(nu/2, 1/2).
double student_t_two_sided_p(double t, double nu);

/// Standard normal quantile.
double normal_quantile(double p);

/// Per-test significance that keeps the family-wise rate at alpha over m independent tests:
/// 1 - (1 - alpha)^(1/m) (Sidak 1967).
double sidak(double alpha, int m);

}  // namespace brdfkit::montecarlo
