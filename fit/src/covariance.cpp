#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "brdfkit/core/parallel.hpp"
#include "brdfkit/fit/residual.hpp"

namespace brdfkit::fit {

// 1-sigma of the free parameters from the cluster-robust sandwich covariance at the optimum,
//   V = A^-1 B A^-1,  A = J^T J,  B = sum over samples i of g_i g_i^T,  g_i = J_i^T e_i,
// J_i (3 x p) and r_i the rows of sample i's three channels, which share the measurement's
// noise (a cluster), and e_i its residuals corrected for leverage: e_i = (I - H_ii)^-1 r_i with
// H_ii = J_i A^-1 J_i^T (CR3, Bell and McCaffrey 2002; the jackknife form of the sandwich).
// Plain residuals (e_i = r_i, "CR0") are too small where a few samples carry a parameter (the
// specular peak of a sparse goniometric grid holds alpha, ks and eta): the fit pulls those
// residuals toward the data by their leverage. On 60 re-measurements of an ASTM-like grid
// CR0 gave 0.87 of the parameters within 2-sigma (tests/fit/coverage_test.cpp).
// A and B are accumulated block by block (Ceres' Covariance would form the 3N x p Jacobian), on
// every core. A needs a pass over the samples only when the caller has no J^T J at x (jtj: the
// polish's, BlockTap, where its last Jacobian was at x); B always takes one, after A^-1 is known.
// Keeping each sample's J_i and r_i from A's pass for B's (0.3 GB for a MERL table) was slower,
// 0.51-0.60 s against 0.44-0.47 s on gold (bench_fit_cli's table), because fresh memory is
// expensive on the VM measured here (first touch of 300 MB: 0.13-0.95 s, by the page faults).
namespace {

// at most kMaxSlots free: fixed-capacity matrices, no heap allocation per sample
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSlots, kMaxSlots>;
using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<int> free_slots(const Structure& structure) {
  const std::vector<bool> free = free_parameters(structure);
  std::vector<int> fi;
  for (int i = 0; i < slot_count(structure); ++i)
    if (free[static_cast<std::size_t>(i)]) fi.push_back(i);
  return fi;
}

// fn(J, r, acc) for every block of `all` at x: J its rows (3 per sample) in the free columns
// fi, r its residuals, over the fit's threads; returns the summed results. Per block rather
// than per sample, so that the products are matrix products (a third of the covariance's time
// on a MERL fit went to 3 x nf products of dynamic size, sample by sample).
template <class Fn>
Mat accumulate(const Structure& structure, const std::vector<Prepared>& all,
               const std::vector<double>& x, const FitOptions& o, const std::vector<int>& fi,
               Fn&& fn) {
  const int slots = slot_count(structure);
  const Eigen::Index nf = static_cast<Eigen::Index>(fi.size());
  const std::size_t bs = std::max<std::size_t>(1, o.block_size);
  const std::size_t nblocks = (all.size() + bs - 1) / bs;
  const int parts = resolved_threads(o);
  {
    std::vector<Mat> part(static_cast<std::size_t>(parts), Mat::Zero(nf, nf));
    core::parallel_ranges(
        nblocks, parts,
        [&](std::size_t b0, std::size_t b1, int p) {
          std::vector<double> jac(3 * bs * static_cast<std::size_t>(slots));
          Eigen::VectorXd r(static_cast<Eigen::Index>(3 * bs));
          const double* params[] = {x.data()};
          double* jacs[] = {jac.data()};
          Block j(static_cast<Eigen::Index>(3 * bs), nf);
          for (std::size_t blk = b0; blk < b1; ++blk) {
            const std::size_t b = blk * bs, n = std::min(bs, all.size() - b);
            std::unique_ptr<ceres::CostFunction> cf(
                make_block_cost(structure, o.loss, all.data() + b, n, o.robust));
            cf->Evaluate(params, r.data(), jacs);
            const Eigen::Index rows = static_cast<Eigen::Index>(3 * n);
            for (Eigen::Index row = 0; row < rows; ++row)
              for (Eigen::Index u = 0; u < nf; ++u)
                j(row, u) = jac[static_cast<std::size_t>(row) * static_cast<std::size_t>(slots) +
                                static_cast<std::size_t>(fi[static_cast<std::size_t>(u)])];
            fn(j.topRows(rows), r.head(rows), part[static_cast<std::size_t>(p)]);
          }
        },
        1);  // every block its own part if need be: a MERL table has ~900 blocks
    Mat sum = Mat::Zero(nf, nf);
    for (const Mat& m : part) sum += m;
    return sum;
  }
}

Mat jtj_of(const Structure& structure, const std::vector<Prepared>& all,
           const std::vector<double>& x, const FitOptions& o, const std::vector<int>& fi) {
  return accumulate(structure, all, x, o, fi, [](const auto& j, const auto&, Mat& acc) {
    acc.noalias() += j.transpose() * j;
  });
}

}  // namespace

nlohmann::json sandwich_sigma(const Structure& structure, const std::vector<Prepared>& all,
                              const std::vector<double>& x, const FitOptions& o,
                              const std::vector<double>* jtj) {
  const int slots = slot_count(structure);
  const std::vector<int> fi = free_slots(structure);
  const Eigen::Index nf = static_cast<Eigen::Index>(fi.size());
  Mat a(nf, nf);
  if (jtj) {  // the polish's (residual.hpp, BlockTap): the same sum, in another order
    for (Eigen::Index u = 0; u < nf; ++u)
      for (Eigen::Index v = 0; v < nf; ++v)
        a(u, v) = (*jtj)[static_cast<std::size_t>(fi[static_cast<std::size_t>(u)] * slots +
                                                  fi[static_cast<std::size_t>(v)])];
  } else {
    a = jtj_of(structure, all, x, o, fi);
  }
  const Eigen::FullPivLU<Mat> lu(a);
  if (!lu.isInvertible())
    return {{"error",
             "J^T J is singular at the optimum: some parameter is not determined by the data"}};
  const Mat ainv = lu.inverse();
  const Mat b = accumulate(structure, all, x, o, fi, [&](const auto& j, const auto& r, Mat& acc) {
    const Eigen::Index n = j.rows() / 3;
    const Block ja = j * ainv;  // J_i A^-1, every sample's three rows
    Eigen::MatrixXd g(nf, n);   // g_i = J_i^T (I - H_ii)^-1 r_i, one column per sample
    for (Eigen::Index i = 0; i < n; ++i) {
      // M = I - H_ii, symmetric (H_ii = J_i A^-1 J_i^T), its six entries by plain loops over the
      // free columns, and M e = r_i by the adjugate (M is near I: a leverage is ~1 / N); an
      // Eigen product and partialPivLu() per sample, on dynamic-size blocks, were 7% of a MERL
      // fit's CPU
      const double* j0 = &j(3 * i, 0);
      const double* j1 = &j(3 * i + 1, 0);
      const double* j2 = &j(3 * i + 2, 0);
      const double* a0 = &ja(3 * i, 0);
      const double* a1 = &ja(3 * i + 1, 0);
      const double* a2 = &ja(3 * i + 2, 0);
      double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0;
      for (Eigen::Index u = 0; u < nf; ++u) {
        h00 += a0[u] * j0[u], h01 += a0[u] * j1[u], h02 += a0[u] * j2[u];
        h11 += a1[u] * j1[u], h12 += a1[u] * j2[u], h22 += a2[u] * j2[u];
      }
      const double m00 = 1 - h00, m11 = 1 - h11, m22 = 1 - h22, m01 = -h01, m02 = -h02, m12 = -h12;
      const double c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22,
                   c02 = m01 * m12 - m02 * m11;
      const double c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12,
                   c22 = m00 * m11 - m01 * m01;
      const double inv_det = 1 / (m00 * c00 + m01 * c01 + m02 * c02);
      const double r0 = r(3 * i), r1 = r(3 * i + 1), r2 = r(3 * i + 2);
      const double e0 = (c00 * r0 + c01 * r1 + c02 * r2) * inv_det;
      const double e1 = (c01 * r0 + c11 * r1 + c12 * r2) * inv_det;
      const double e2 = (c02 * r0 + c12 * r1 + c22 * r2) * inv_det;
      for (Eigen::Index u = 0; u < nf; ++u) g(u, i) = j0[u] * e0 + j1[u] * e1 + j2[u] * e2;
    }
    acc.noalias() += g * g.transpose();
  });
  if (!b.allFinite())  // leverage 1: without one sample, some parameter is not determined at all
    return {
        {"error", "a single sample determines a parameter (leverage 1): its sigma is not defined"}};
  const Mat v = ainv * b * ainv;
  nlohmann::json sigma;
  for (Eigen::Index u = 0; u < nf; ++u)
    sigma[parameter_name(fi[static_cast<std::size_t>(u)])] = std::sqrt(std::max(0.0, v(u, u)));
  return sigma;
}

std::vector<SigmaDrift> sigma_drift(const Structure& structure, const std::vector<Prepared>& all,
                                    const std::vector<double>& x, const nlohmann::json& sigma,
                                    const std::vector<int>& skip, const FitOptions& o, double t) {
  const std::vector<int> fi = free_slots(structure);
  const Eigen::Index nf = static_cast<Eigen::Index>(fi.size());
  // every k-th sample, at most kSigmaDriftSamples: the factor is a ratio of two J^T J of the
  // same samples
  std::vector<Prepared> sub;
  const std::size_t stride = (all.size() + kSigmaDriftSamples - 1) / kSigmaDriftSamples;
  if (stride > 1)
    for (std::size_t i = 0; i < all.size(); i += stride) sub.push_back(all[i]);
  const std::vector<Prepared>& use = stride > 1 ? sub : all;
  const Eigen::FullPivLU<Mat> lu0(jtj_of(structure, use, x, o, fi));
  if (!lu0.isInvertible()) return {};
  const Mat v0 = lu0.inverse();
  double lo[kMaxSlots], hi[kMaxSlots];
  parameter_bounds(structure, lo, hi);
  std::vector<SigmaDrift> out;
  std::vector<Eigen::Index> index;  // out[i] is free column index[i]
  for (Eigen::Index u = 0; u < nf; ++u) {
    const int slot = fi[static_cast<std::size_t>(u)];
    const std::string name = parameter_name(slot);
    if (std::find(skip.begin(), skip.end(), slot) == skip.end() && sigma.contains(name) &&
        sigma[name].is_number()) {
      out.push_back({name, slot, 1, t, slot});
      index.push_back(u);
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Eigen::Index u = index[i];
    const double s = sigma[out[i].parameter].get<double>();
    for (double sign : {-1.0, 1.0}) {
      // the linearised profile of the parameter: it moves by t sigma, the others to their
      // best values under J^T J (V e_u / V_uu), kept within the search's bounds
      std::vector<double> x1 = x;
      for (Eigen::Index w = 0; w < nf; ++w) {
        const auto k = static_cast<std::size_t>(fi[static_cast<std::size_t>(w)]);
        x1[k] = std::clamp(x[k] + sign * t * s * v0(w, u) / v0(u, u), lo[k], hi[k]);
      }
      const Mat a1 = jtj_of(structure, use, x1, o, fi);
      const Eigen::FullPivLU<Mat> lu1(a1);
      if (!a1.allFinite() || !lu1.isInvertible()) {  // this parameter's end: singular
        out[i].factor = std::numeric_limits<double>::infinity();
        out[i].along_slot = out[i].slot;
        continue;
      }
      // every parameter's sigma at this end: a valley that bends moves the sigma of the
      // parameters it couples, not only of the one whose profile it is
      const Mat v1 = lu1.inverse();
      for (std::size_t j = 0; j < out.size(); ++j) {
        const double ratio = std::sqrt(v1(index[j], index[j]) / v0(index[j], index[j]));
        const double f = ratio > 0 && std::isfinite(ratio)
                             ? std::max(ratio, 1 / ratio)
                             : std::numeric_limits<double>::infinity();
        if (f > out[j].factor) out[j].factor = f, out[j].along_slot = out[i].slot;
      }
    }
  }
  return out;
}

}  // namespace brdfkit::fit
