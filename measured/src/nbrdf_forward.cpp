// nbrdf_forward (nbrdf.hpp): most of `brdfkit check NETWORK.h5` is this function. Compiled once
// per instruction set by Highway (AVX2, SSE4 and the portable EMU128), the best one chosen at
// run time, where the compiler vectorises the loop over a layer's units. Not AVX-512: 21 units
// are two 8-lane vectors and 5 left over, and `check aluminium.h5 --samples 2097152` took 1.05x
// the time of the AVX2 code (4 runs each, in turn, on this 2-core VM). Each unit's sum is added in
// the order of its inputs and this file is compiled with -ffp-contract=off
// (measured/CMakeLists.txt: no FMA where the target has one), so every target gives the plain two
// loops' result to the bit (NeuralBrdf.ForwardPassIsThePlainLoopsToTheBit).
#include <algorithm>
#include <array>
#include <cmath>

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3 | HWY_AVX3_DL)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "nbrdf_forward.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

#include "brdfkit/measured/nbrdf.hpp"

HWY_BEFORE_NAMESPACE();
namespace brdfkit::measured::HWY_NAMESPACE {
namespace {

// One dense layer, y_j = b_j + x_0 W_0j + x_1 W_1j + ..., its units innermost: Keras stores W as
// [inputs][units], so the loop over j runs along a row and the compiler vectorises it.
template <int In, int Out>
inline void dense(const float* w, const float* b, const double* x, double* y) {
  for (int j = 0; j < Out; ++j) y[j] = b[j];
  for (int i = 0; i < In; ++i) {
    const double xi = x[i];
    for (int j = 0; j < Out; ++j) y[j] += xi * static_cast<double>(w[i * Out + j]);
  }
}

}  // namespace

void forward_target(const NbrdfWeights* w, const std::array<double, 6>* x, Rgb<double>* out) {
  double a1[21], a2[21], y[3];
  dense<6, 21>(w->w1.data(), w->b1.data(), x->data(), a1);
  for (double& v : a1) v = std::max(v, 0.0);
  dense<21, 21>(w->w2.data(), w->b2.data(), a1, a2);
  for (double& v : a2) v = std::max(v, 0.0);
  dense<21, 3>(w->w3.data(), w->b3.data(), a2, y);
  *out = {std::max(std::expm1(y[0]), 0.0), std::max(std::expm1(y[1]), 0.0),
          std::max(std::expm1(y[2]), 0.0)};
}

}  // namespace brdfkit::measured::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace brdfkit::measured {
HWY_EXPORT(forward_target);

Rgb<double> nbrdf_forward(const NbrdfWeights& w, const std::array<double, 6>& x) {
  Rgb<double> out;
  HWY_DYNAMIC_DISPATCH(forward_target)(&w, &x, &out);
  return out;
}
}  // namespace brdfkit::measured
#endif
