// owen_scramble() (random.hpp) over an array, on Highway's lanes: compiled once per instruction
// set (AVX-512, AVX2, SSE4 and the portable EMU128), the best one chosen at run time. Integer
// operations only, so every target gives owen_scramble()'s bits exactly; the tail shorter than a
// vector takes the scalar function itself.
#include "owen_lanes.hpp"

#include <cstddef>
#include <cstdint>

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "owen_lanes.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

#include "brdfkit/montecarlo/random.hpp"

HWY_BEFORE_NAMESPACE();
namespace brdfkit::montecarlo::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void owen_scramble_target(const std::uint32_t* in, std::uint32_t* out, std::size_t n,
                          std::uint32_t seed) {
  const hn::ScalableTag<std::uint32_t> du;
  using V = hn::Vec<decltype(du)>;
  const std::size_t lanes = hn::Lanes(du);
  const V s = hn::Set(du, seed), one = hn::Set(du, 1u);
  // hash32 (random.hpp), lane by lane
  auto hash = [&](V x) HWY_ATTR {
    x = hn::Xor(x, hn::ShiftRight<16>(x));
    x = hn::Mul(x, hn::Set(du, 0x7feb352du));
    x = hn::Xor(x, hn::ShiftRight<15>(x));
    x = hn::Mul(x, hn::Set(du, 0x846ca68bu));
    return hn::Xor(x, hn::ShiftRight<16>(x));
  };
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const V x = hn::LoadU(du, in + i);
    V o = hn::Zero(du);
    for (int b = 31; b >= 0; --b) {
      // owen_flip(x, b, seed): the hash of the digits above b, with a marker bit at 31 - b
      const V prefix = b == 31 ? hn::Zero(du) : hn::ShiftRightSame(x, b + 1);
      const V key = hn::Or(prefix, hn::Set(du, 1u << (31 - b)));
      const V flip = hn::ShiftRight<31>(hash(hn::Xor(hn::Mul(key, hn::Set(du, 0x9e3779b9u)), s)));
      const V digit = hn::And(hn::ShiftRightSame(x, b), one);
      o = hn::Or(o, hn::ShiftLeftSame(hn::Xor(digit, flip), b));
    }
    hn::StoreU(o, du, out + i);
  }
  for (; i < n; ++i) out[i] = owen_scramble(in[i], seed);
}

}  // namespace brdfkit::montecarlo::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace brdfkit::montecarlo {
HWY_EXPORT(owen_scramble_target);

namespace detail {
void owen_scramble_lanes(const std::uint32_t* in, std::uint32_t* out, std::size_t n,
                         std::uint32_t seed) {
  HWY_DYNAMIC_DISPATCH(owen_scramble_target)(in, out, n, seed);
}
}  // namespace detail
}  // namespace brdfkit::montecarlo
#endif
