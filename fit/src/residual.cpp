#include "brdfkit/fit/residual.hpp"

#include <algorithm>
#include <cmath>

namespace brdfkit::fit {
namespace {

using std::cbrt;
using std::log1p;

// The loss's transform t(v) of a cosine-weighted value v = f cos_i, and dt/dv.
struct Transform {
  Loss loss;
  double operator()(double v) const {
    switch (loss) {
      case Loss::ngan_l2: return v;
      case Loss::log: return std::log1p(v);
      default: return std::cbrt(std::max(v, 0.0));
    }
  }
  double derivative(double v) const {
    switch (loss) {
      case Loss::ngan_l2: return 1;
      case Loss::log: return 1 / (1 + v);
      default: {
        const double c = std::cbrt(std::max(v, 1e-12));  // cbrt is vertical at 0
        return 1 / (3 * c * c);
      }
    }
  }
};

template <class T>
MaterialParams<T> params_from(const MaterialParams<double>& s, const T* x, bool kd_ks) {
  MaterialParams<T> p = cast_params<T>(s);
  if (kd_ks) {
    p.kd = Rgb<T>(x[kKd], x[kKd + 1], x[kKd + 2]);
    p.ks = Rgb<T>(x[kKs], x[kKs + 1], x[kKs + 2]);
  }
  using std::exp;
  p.alpha_x = exp(x[kLogAlphaX]);
  p.alpha_y = s.alpha_x == s.alpha_y ? p.alpha_x : exp(x[kLogAlphaY]);
  switch (s.fresnel) {
    case FresnelType::dielectric: p.eta = Rgb<T>(x[kFresnel0]); break;
    case FresnelType::conductor:
      p.eta = Rgb<T>(x[kFresnel0]);
      p.k = Rgb<T>(x[kFresnel1]);
      break;
    case FresnelType::schlick: p.f0 = Rgb<T>(x[kFresnel0]); break;
    case FresnelType::none: break;
  }
  update_derived(p);
  return p;
}

// N: derivative slots of the Jet, one per free nonlinear parameter (log alpha_x, log alpha_y,
// fresnel 0, fresnel 1, in that order, skipping fixed ones).
template <int N>
class BlockCost : public ceres::CostFunction {
 public:
  BlockCost(const MaterialParams<double>& s, Loss loss, const Prepared* samples, std::size_t count)
      : s_(s), t_{loss}, samples_(samples), count_(count) {
    set_num_residuals(static_cast<int>(3 * count));
    mutable_parameter_block_sizes()->push_back(kParams);
    const std::vector<bool> free = free_parameters(s);
    for (int k = 0; k < 4; ++k)
      if (free[static_cast<std::size_t>(kLogAlphaX + k)]) slot_[nslots_++] = kLogAlphaX + k;
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    using J = ceres::Jet<double, N>;
    const double* x = parameters[0];
    const bool jac = jacobians && jacobians[0];
    const MaterialParams<double> pd = params_from<double>(s_, x, false);
    MaterialParams<J> pj;
    if (jac) {
      J xj[kParams];
      for (int i = 0; i < kParams; ++i) xj[i] = J(x[i]);
      for (int k = 0; k < nslots_; ++k) xj[slot_[k]].v[k] = 1;
      pj = params_from<J>(s_, xj, false);
    }
    const double inv_pi = math::kInvPi;
    for (std::size_t j = 0; j < count_; ++j) {
      const Prepared& smp = samples_[j];
      const double cos_i = smp.wi.z;
      double shape, ds[N > 0 ? N : 1] = {};
      if (jac) {
        const J sj = specular_shape(pj, smp);
        shape = sj.a;
        for (int k = 0; k < N; ++k) ds[k] = sj.v[k];
      } else {
        shape = specular_shape(pd, smp);
      }
      for (int c = 0; c < 3; ++c) {
        const double f = x[kKd + c] * inv_pi + x[kKs + c] * shape;
        const double v = f * cos_i;
        const std::size_t row = 3 * j + static_cast<std::size_t>(c);
        residuals[row] = smp.sw * (t_(v) - smp.y[c]);
        if (jac) {
          const double dr_df = smp.sw * t_.derivative(v) * cos_i;
          double* jr = jacobians[0] + row * kParams;
          for (int k = 0; k < kParams; ++k) jr[k] = 0;
          jr[kKd + c] = dr_df * inv_pi;
          jr[kKs + c] = dr_df * shape;
          for (int k = 0; k < nslots_; ++k) jr[slot_[k]] = dr_df * x[kKs + c] * ds[k];
        }
      }
    }
    return true;
  }

 private:
  MaterialParams<double> s_;
  Transform t_;
  const Prepared* samples_;
  std::size_t count_;
  int slot_[4] = {0, 0, 0, 0};
  int nslots_ = 0;
};

struct NaiveResidual {
  MaterialParams<double> s;
  Loss loss;
  Prepared smp;
  template <class T>
  bool operator()(const T* x, T* r) const {
    const MaterialParams<T> p = params_from<T>(s, x, true);
    const Rgb<T> f = eval_material(p, Vec3<T>(T(smp.wi.x), T(smp.wi.y), T(smp.wi.z)),
                                   Vec3<T>(T(smp.wo.x), T(smp.wo.y), T(smp.wo.z)));
    for (int c = 0; c < 3; ++c) {
      const T v = f[c] * T(smp.wi.z);
      T t;
      if (loss == Loss::ngan_l2) t = v;
      else if (loss == Loss::log) t = log1p(v);
      else t = cbrt(v < T(1e-36) ? T(1e-36) : v);
      r[c] = T(smp.sw) * (t - T(smp.y[c]));
    }
    return true;
  }
};

}  // namespace

std::vector<Prepared> prepare(const measured::Table& t, Loss loss) {
  const Transform tr{loss};
  std::vector<Prepared> out;
  out.reserve(t.samples.size());
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const measured::Sample& s = t.samples[i];
    Prepared p;
    p.wi = s.wi;
    p.wo = s.wo;
    p.g = half_vector(s.wi, s.wo);
    p.sw = std::sqrt(s.weight);
    const Rgb<double> f = t.f(i);
    for (int c = 0; c < 3; ++c) p.y[c] = tr(f[c] * s.wi.z);
    out.push_back(p);
  }
  return out;
}

ceres::CostFunction* make_block_cost(const MaterialParams<double>& s, Loss loss, const Prepared* samples,
                                     std::size_t count) {
  const std::vector<bool> free = free_parameters(s);
  const int n = static_cast<int>(std::count(free.begin() + kLogAlphaX, free.end(), true));
  switch (n) {
    case 0: return new BlockCost<1>(s, loss, samples, count);  // Lambert: no nonlinear parameter
    case 1: return new BlockCost<1>(s, loss, samples, count);
    case 2: return new BlockCost<2>(s, loss, samples, count);
    case 3: return new BlockCost<3>(s, loss, samples, count);
    default: return new BlockCost<4>(s, loss, samples, count);
  }
}

ceres::CostFunction* make_naive_cost(const MaterialParams<double>& s, Loss loss, const Prepared& sample) {
  return new ceres::AutoDiffCostFunction<NaiveResidual, 3, kParams>(new NaiveResidual{s, loss, sample});
}

}  // namespace brdfkit::fit
