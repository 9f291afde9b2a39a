#include "brdfkit/fit/residual.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <thread>

#include "brdfkit/core/huge_pages.hpp"
#include "brdfkit/core/parallel.hpp"
#include "shape_lanes.hpp"

namespace brdfkit::fit {
namespace {

// The robust loss rho, applied per residual to the unweighted loss difference u = t(f) - t(y)
// (so its scale a is in the loss's own units, whatever the number of samples and their solid-
// angle weights w), as the exact reformulation r' = sqrt(w) sign(u) sqrt(rho(u^2)): the solver
// minimises 1/2 sum r'^2 = 1/2 sum w rho(u^2), the robust objective of every single residual.
// (Ceres' own LossFunction acts on a whole residual block, i.e. on the summed squares of 1024
// samples, which would down-weight blocks, not outliers.) du'/du = rho'(s) |u| / sqrt(rho(s)),
// which tends to rho'(0) = 1 as u -> 0.
struct RobustTransform {
  Robust::Kind kind;
  double b;  // a^2
  explicit RobustTransform(const Robust& r) : kind(r.kind), b(r.scale * r.scale) {}
  // rho(s) and rho'(s), the functions of Ceres' HuberLoss, CauchyLoss and SoftLOneLoss, in
  // forms without cancellation for s << a^2 (Ceres' soft_l1, 2b (sqrt(1 + s/b) - 1), keeps
  // only ~1e-10 of relative precision there)
  void rho(double s, double& v, double& d) const {
    switch (kind) {
      case Robust::Kind::huber:
        if (s <= b) {
          v = s, d = 1;
        } else {
          const double r = std::sqrt(s), a = std::sqrt(b);
          v = 2 * a * r - b, d = a / r;
        }
        return;
      case Robust::Kind::cauchy:
        v = b * std::log1p(s / b), d = 1 / (1 + s / b);
        return;
      case Robust::Kind::soft_l1: {
        const double q = std::sqrt(1 + s / b);
        v = 2 * s / (q + 1), d = 1 / q;
        return;
      }
      case Robust::Kind::none:
        v = s, d = 1;
        return;
    }
  }
  // u in, u' = sign(u) sqrt(rho(u^2)) out; returns du'/du
  double apply(double& u) const {
    if (kind == Robust::Kind::none) return 1;
    const double s = u * u;
    double v = s, d = 1;
    rho(s, v, d);
    if (!(s > 0) || !(v > 0)) return d;
    const double root = std::sqrt(v), scale = d * std::abs(u) / root;
    u = std::copysign(root, u);
    return scale;
  }
};

// Cholesky with a rank cut: R (upper triangular, row-major n x n) with
// R^T R = A for positive semidefinite A; a pivot below 1e-12 of its diagonal (a column that the
// block's data cannot distinguish from earlier ones, or a fixed parameter's zero column) gives
// a zero row. Then z with R^T z = b on the nonzero rows.
void compress(const double* a, const double* b, int n, double* r, double* z) {
  for (int i = 0; i < n * n; ++i) r[i] = 0;
  for (int k = 0; k < n; ++k) {
    double d = a[k * n + k];
    for (int m = 0; m < k; ++m) d -= r[m * n + k] * r[m * n + k];
    if (!(d > 1e-12 * a[k * n + k]) || !(d > 0)) {
      z[k] = 0;
      continue;
    }
    const double rk = std::sqrt(d);
    r[k * n + k] = rk;
    for (int j = k + 1; j < n; ++j) {
      double v = a[k * n + j];
      for (int m = 0; m < k; ++m) v -= r[m * n + k] * r[m * n + j];
      r[k * n + j] = v / rk;
    }
    double v = b[k];
    for (int m = 0; m < k; ++m) v -= r[m * n + k] * z[m];
    z[k] = v / rk;
  }
}

// N: derivative slots of the Jet, at least one per free nonlinear parameter of a lobe (log
// alpha_x, log alpha_y, then the Fresnel slots, in slot order, skipping fixed ones). Each lobe's
// Jets carry its own slots' derivatives only (a lobe's shape depends on no other lobe's
// parameters): two lobes take half the derivative arithmetic of one Jet over both lobes' slots,
// to the same numbers, since a Jet's derivative components never mix.
// n = slot_count(structure): kParams per lobe.
//
// Two output forms of the same residuals:
// - dense: 3 residuals per sample (one per channel) and their Jacobian rows;
// - compressed: n + 1 residuals for the whole block. With J, r the dense block's
//   Jacobian and residuals, it returns R (J^T J = R^T R, Cholesky) with residuals z
//   (R^T z = J^T r) and one more residual e = sqrt(|r|^2 - |z|^2) whose Jacobian row is 0.
//   Then cost (1/2 |r|^2), gradient (J^T r), normal matrix (J^T J) and its diagonal (the LM
//   damping and Jacobi scaling) are those of the dense block, so Levenberg-Marquardt takes the
//   same steps, but Ceres handles 15 rows per block instead of 3 per sample (3072): on a MERL
//   table it no longer writes, zeroes and multiplies a 2.7M x 14 dense Jacobian. Without a
//   Jacobian request only |r| is needed: z = 0, e = |r|.
// Several lobes: f_c = kd_c / pi + sum_l ks_lc S_lc, each S_l's Jet carrying the derivatives of
// its own lobe's slots only, so df_c/d(slot k) = sum_l ks_lc dS_lc/dk.
template <int N>
class BlockCost : public ceres::CostFunction {
  /// the most nonzeros of a residual row: kd_c, each lobe's ks_c and nonlinear slots
  static constexpr int kMaxRow = 1 + kMaxFitLobes + kMaxFitLobes * kMaxNonlinear;

 public:
  BlockCost(const Structure& s, Loss loss, const Robust& robust, const Prepared* samples,
            std::size_t count, bool compressed, BlockTap* tap)
      : s_(s),
        n_(slot_count(s)),
        t_{loss},
        robust_(robust),
        samples_(samples),
        count_(count),
        compressed_(compressed),
        tap_(tap) {
    if (tap_) {
      tap_->x.assign(static_cast<std::size_t>(n_), std::nan(""));
      tap_->jtj.assign(static_cast<std::size_t>(n_ * n_), 0.0);
    }
    set_num_residuals(compressed ? n_ + 1 : static_cast<int>(3 * count));
    mutable_parameter_block_sizes()->push_back(n_);
    const std::vector<bool> free = free_parameters(s);
    for (int k = 0; k < n_; ++k)
      if (k % kParams >= kLogAlphaX && free[static_cast<std::size_t>(k)]) {
        const int l = k / kParams;
        slot_[l][nslots_[l]++] = k;
      }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const bool jac = jacobians && jacobians[0];
    const int n = n_;
    if (!compressed_) {
      rows(parameters[0], jac, [&](std::size_t begin, std::size_t count, const RowTile& t) {
        for (std::size_t j = 0; j < count; ++j)
          for (int c = 0; c < 3; ++c) {
            const std::size_t row = 3 * (begin + j) + static_cast<std::size_t>(c);
            residuals[row] = t.r[c][j];
            if (!jac) continue;
            double* jr = jacobians[0] + row * static_cast<std::size_t>(n);
            for (int k = 0; k < n; ++k) jr[k] = 0;
            for (int k = 0; k < t.m; ++k) jr[t.idx[c][k]] = t.val[c][k][j];
          }
      });
      return true;
    }
    // A channel's rows have their nonzeros at the same slots in every sample (kd_c, each lobe's
    // ks_c, the nonlinear slots): J^T J and J^T r are summed per channel in a compact m x m
    // (upper triangle) and scattered into the slots' n x n once per block. Summed straight into
    // n x n, the three channels' rows updated the shared nonlinear entries back to back, each
    // update waiting on the last through memory: 18% of a two-lobe fit's time.
    double ss = 0;
    double ac[3][kMaxRow * kMaxRow] = {}, bc[3][kMaxRow] = {};
    int cidx[3][kMaxRow] = {}, cm[3] = {};
    // On SIMD lanes the sums run over the tile's planes (dot products, shape_lanes.cpp);
    // otherwise sample by sample, channel by channel
    const bool lanes = detail::shapes_lanes_enabled();
    rows(parameters[0], jac, [&](std::size_t, std::size_t count, const RowTile& t) {
      const int m = t.m;
      for (int c = 0; c < 3; ++c)
        if (cm[c] == 0) std::copy(t.idx[c], t.idx[c] + m, cidx[c]), cm[c] = m;
      if (lanes) {
        for (int c = 0; c < 3; ++c)
          detail::accumulate_lanes(&t.val[c][0][0], m, t.r[c], count, ac[c], kMaxRow, bc[c], &ss);
        return;
      }
      for (std::size_t j = 0; j < count; ++j)
        for (int c = 0; c < 3; ++c) {
          const double r = t.r[c][j];
          ss += r * r;
          double* ar = ac[c];
          double* br = bc[c];
          for (int u = 0; u < m; ++u) {
            br[u] += t.val[c][u][j] * r;
            const double vu = t.val[c][u][j];
            for (int v = u; v < m; ++v) ar[u * kMaxRow + v] += vu * t.val[c][v][j];
          }
        }
    });
    double a[kMaxSlots * kMaxSlots] = {}, b[kMaxSlots] = {};
    for (int c = 0; c < 3; ++c)
      for (int u = 0; u < cm[c]; ++u) {
        const int i = cidx[c][u];
        b[i] += bc[c][u];
        for (int v = u; v < cm[c]; ++v) {
          const int j = cidx[c][v];
          a[i * n + j] += ac[c][u * kMaxRow + v];
          if (j != i) a[j * n + i] += ac[c][u * kMaxRow + v];
        }
      }
    for (int k = 0; k < n; ++k) residuals[k] = 0;
    if (!jac) {
      residuals[n] = std::sqrt(ss);
      return true;
    }
    if (tap_) {
      std::copy(parameters[0], parameters[0] + n, tap_->x.begin());
      std::copy(a, a + n * n, tap_->jtj.begin());
    }
    double* rm = jacobians[0];  // (n + 1) x n, row-major
    compress(a, b, n, rm, residuals);
    double zz = 0;
    for (int k = 0; k < n; ++k) zz += residuals[k] * residuals[k];
    residuals[n] = std::sqrt(std::max(0.0, ss - zz));
    for (int k = 0; k < n; ++k) rm[n * n + k] = 0;
    return true;
  }

 private:
  /// The residual rows of a tile of samples: row 3 j + c of the tile is sample j's channel c.
  /// Every row of a channel has its m Jacobian nonzeros at the same slots idx[c] (kd_c, each
  /// lobe's ks_c, the lobes' nonlinear slots); m = 0 without a Jacobian.
  struct RowTile {
    int m = 0;
    int idx[3][kMaxRow];
    double r[3][detail::kShapeTile];
    double val[3][kMaxRow][detail::kShapeTile];
  };
  // sink(begin, count, tile) for every tile of samples [begin, begin + count)
  template <class Sink>
  void rows(const double* x, bool jac, Sink&& sink) const {
    using J = ceres::Jet<double, N>;
    const std::size_t lobes = s_.size();
    const std::vector<MaterialParams<double>> pd = unpack_lobes<double>(s_, x, false);
    std::vector<MaterialParams<J>> pj;
    if (jac) {
      J xj[kMaxSlots];
      for (int i = 0; i < n_; ++i) xj[i] = J(x[i]);
      for (std::size_t l = 0; l < lobes; ++l)
        for (int k = 0; k < nslots_[l]; ++k) xj[slot_[l][k]].v[k] = 1;
      pj = unpack_lobes<J>(s_, xj, false);
    }
    const double inv_pi = core::kInvPi;
    RowTile rt;
    // Each lobe's shapes S_c and their derivatives dS_c/d(slot), a tile of samples at a time,
    // in planes: SIMD lanes where the CPU has them (shape_lanes.cpp), else per sample here
    constexpr std::size_t kT = detail::kShapeTile;
    const bool lanes = detail::shapes_lanes_enabled();
    double shape[kMaxFitLobes][3 * kT], dshape[kMaxFitLobes][3 * N * kT];
    for (std::size_t begin = 0; begin < count_; begin += kT) {
      const std::size_t tile = std::min(kT, count_ - begin);
      const Prepared* ts = samples_ + begin;
      for (std::size_t l = 0; l < lobes; ++l) {
        if (lanes) {
          if (jac)
            detail::shapes_lanes<N>(pj[l], ts, tile, shape[l], dshape[l]);
          else
            detail::shapes_lanes(pd[l], ts, tile, shape[l]);
          continue;
        }
        for (std::size_t j = 0; j < tile; ++j) {
          if (jac) {
            J sj[3];
            specular_shapes(pj[l], ts[j], sj);
            for (int c = 0; c < 3; ++c) {
              shape[l][c * kT + j] = sj[c].a;
              for (int k = 0; k < N; ++k) dshape[l][(c * N + k) * kT + j] = sj[c].v[k];
            }
          } else {
            double sd[3];
            specular_shapes(pd[l], ts[j], sd);
            for (int c = 0; c < 3; ++c) shape[l][c * kT + j] = sd[c];
          }
        }
      }
      // f cos_i per channel, and its loss transform (on SIMD lanes too, as prepare() does)
      double fv[3][kT], tv[3][kT];
      for (std::size_t j = 0; j < tile; ++j)
        for (int c = 0; c < 3; ++c) {
          double f = x[kKd + c] * inv_pi;
          for (std::size_t l = 0; l < lobes; ++l)
            f += x[kParams * static_cast<int>(l) + kKs + c] * shape[l][c * kT + j];
          fv[c][j] = f * ts[j].wi.z;
        }
      for (int c = 0; c < 3; ++c) detail::transform(t_, fv[c], tv[c], tile);
      // a channel at a time, each Jacobian column's plane filled in one loop over the tile
      // (contiguous, vectorised; sample by sample its stores were kT apart: 7% of a MERL fit)
      for (int c = 0; c < 3; ++c) {
        double dr_df[kT];
        for (std::size_t j = 0; j < tile; ++j) {
          const Prepared& smp = ts[j];
          double u = tv[c][j] - smp.y[c];
          const double robust_scale = robust_.apply(u);
          rt.r[c][j] = smp.sw * u;
          if (jac) dr_df[j] = robust_scale * smp.sw * t_.derivative(fv[c][j]) * smp.wi.z;
        }
        if (!jac) continue;
        int m = 0;
        int* idx = rt.idx[c];
        idx[m] = kKd + c;
        for (std::size_t j = 0; j < tile; ++j) rt.val[c][m][j] = dr_df[j] * inv_pi;
        ++m;
        for (std::size_t l = 0; l < lobes; ++l, ++m) {
          idx[m] = kParams * static_cast<int>(l) + kKs + c;
          const double* sh = shape[l] + c * kT;
          for (std::size_t j = 0; j < tile; ++j) rt.val[c][m][j] = dr_df[j] * sh[j];
        }
        // ks_c dS_c/dk for each lobe's nonlinear slots
        for (std::size_t l = 0; l < lobes; ++l) {
          const double ks = x[kParams * static_cast<int>(l) + kKs + c];
          for (int k = 0; k < nslots_[l]; ++k, ++m) {
            idx[m] = slot_[l][k];
            const double* ds = dshape[l] + (c * N + k) * kT;
            for (std::size_t j = 0; j < tile; ++j) rt.val[c][m][j] = dr_df[j] * (ks * ds[j]);
          }
        }
        rt.m = m;
      }
      sink(begin, tile, static_cast<const RowTile&>(rt));
    }
  }

  Structure s_;
  int n_;
  LossTransform t_;
  RobustTransform robust_;
  const Prepared* samples_;
  std::size_t count_;
  bool compressed_;
  BlockTap* tap_;
  int slot_[kMaxFitLobes][kMaxNonlinear] = {};  ///< each lobe's free nonlinear slots
  int nslots_[kMaxFitLobes] = {};
};

struct NaiveResidual {
  MaterialParams<double> s;
  Loss loss;
  Prepared smp;
  template <class T>
  bool operator()(const T* x, T* r) const {
    const MaterialParams<T> p = unpack<T>(s, x, true);
    const Rgb<T> f = eval_material(p, Vec3<T>(T(smp.wi.x), T(smp.wi.y), T(smp.wi.z)),
                                   Vec3<T>(T(smp.wo.x), T(smp.wo.y), T(smp.wo.z)));
    const LossTransform t{loss};
    for (int c = 0; c < 3; ++c) {
      r[c] = T(smp.sw) * (t(f[c] * T(smp.wi.z)) - T(smp.y[c]));
    }
    return true;
  }
};

}  // namespace

std::vector<Prepared> prepare(const measured::Table& t, Loss loss) {
  const LossTransform tr{loss};
  std::vector<Prepared> out;
  out.reserve(t.samples.size());
  const int parts = std::thread::hardware_concurrency() < 2 ? 1 : 2;
  core::advise_huge_pages(out.data(), t.samples.size() * sizeof(Prepared));
  core::populate_in_parallel(out.data(), t.samples.size() * sizeof(Prepared), parts);
  out.resize(t.samples.size());
  auto range = [&](std::size_t begin, std::size_t end) {
    constexpr std::size_t kT = detail::kShapeTile;
    double v[3][kT], y[3][kT];
    for (std::size_t b = begin; b < end; b += kT) {
      const std::size_t n = std::min(kT, end - b);
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t i = b + j;
        const measured::Sample& s = t.samples[i];
        Prepared& p = out[i];
        p.wi = s.wi;
        p.wo = s.wo;
        p.sw = std::sqrt(s.weight);
        const Rgb<double> f = t.f(i);
        for (int c = 0; c < 3; ++c) v[c][j] = f[c] * s.wi.z;
      }
      for (int c = 0; c < 3; ++c) detail::transform(tr, v[c], y[c], n);
      for (std::size_t j = 0; j < n; ++j)
        for (int c = 0; c < 3; ++c) out[b + j].y[c] = y[c][j];
    }
  };
  // a MERL table has ~1M samples (log1p or cbrt each): worth a second core
  const std::size_t n = out.size();
  core::parallel_ranges(
      n, parts, [&](std::size_t begin, std::size_t end, int) { range(begin, end); }, 100000);
  return out;
}

ceres::CostFunction* make_block_cost(const Structure& s, Loss loss, const Prepared* samples,
                                     std::size_t count, const Robust& robust, bool compressed,
                                     BlockTap* tap) {
  if (s.empty() || static_cast<int>(s.size()) > kMaxFitLobes)
    throw std::invalid_argument("the fitter takes 1 to " + std::to_string(kMaxFitLobes) +
                                " specular lobes");
  const std::vector<bool> free = free_parameters(s);
  int n = 0;  // the most free nonlinear slots of any lobe: the Jets' size (BlockCost)
  for (std::size_t l = 0; l < s.size(); ++l) {
    int nl = 0;
    for (std::size_t k = l * kParams; k < (l + 1) * kParams; ++k)
      nl += free[k] && k % kParams >= kLogAlphaX;
    n = std::max(n, nl);
  }
  switch (n) {
    case 0:  // Lambert: no nonlinear parameter
    case 1:
      return new BlockCost<1>(s, loss, robust, samples, count, compressed, tap);
    case 2:
      return new BlockCost<2>(s, loss, robust, samples, count, compressed, tap);
    case 3:
      return new BlockCost<3>(s, loss, robust, samples, count, compressed, tap);
    case 4:
      return new BlockCost<4>(s, loss, robust, samples, count, compressed, tap);
    default:  // per-channel Fresnel (5-8): unused derivative slots stay 0
      return new BlockCost<kMaxNonlinear>(s, loss, robust, samples, count, compressed, tap);
  }
}

ceres::CostFunction* make_block_cost(const MaterialParams<double>& s, Loss loss,
                                     const Prepared* samples, std::size_t count,
                                     const Robust& robust, bool compressed) {
  return make_block_cost(Structure{s}, loss, samples, count, robust, compressed);
}

ceres::CostFunction* make_naive_cost(const MaterialParams<double>& s, Loss loss,
                                     const Prepared& sample) {
  return new ceres::AutoDiffCostFunction<NaiveResidual, 3, kParams>(
      new NaiveResidual{s, loss, sample});
}

}  // namespace brdfkit::fit
