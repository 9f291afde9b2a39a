// measured::Merl::read: MERL .binary. Each input is read twice: as the whole file (the header,
// truncation and trailing-byte checks), and, when it is a 12-byte header followed by whole
// doubles, as that header followed by the doubles repeated to exactly the size of a MERL file, so
// that the value checks and the success path are reached too (a 35 MB input never is). Writing
// and reading 35 MB makes those runs slow; inputs with a partial double stay fast.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/merl.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::measured;

void check(const Merl& m) {
  fuzz::require(m.valid_count() <= kMerlSize, "at most every bin is valid");
  Rgb<double> f;
  for (std::size_t i = 0; i < kMerlSize; i += 9973)
    if (m.at(i, f)) fuzz::require(fuzz::finite(f) && f.x >= 0 && f.y >= 0 && f.z >= 0, "at()");
  const Vec3<double> wi(0.3, 0.1, 0.95), wo(-0.5, 0.2, 0.84);
  if (m.lookup_interpolated(wi, wo, f)) fuzz::require(fuzz::finite(f), "lookup_interpolated()");
  if (m.lookup_nearest(wi, wo, f)) fuzz::require(fuzz::finite(f), "lookup_nearest()");
}

void read(const std::uint8_t* data, std::size_t size) {
  try {
    check(Merl::read(fuzz::write_input("input.binary", data, size)));
  } catch (const core::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  read(data, size);
  if (size <= 12 || size >= kMerlFileBytes || (size - 12) % sizeof(double) != 0) return 0;
  static std::vector<std::uint8_t> full(kMerlFileBytes);
  std::memcpy(full.data(), data, size);
  // the repetition doubles: a prefix that is a whole number of periods is copied after itself
  for (std::size_t filled = size - 12, body = kMerlFileBytes - 12; filled < body;) {
    const std::size_t n = std::min(filled, body - filled);
    std::memcpy(full.data() + 12 + filled, full.data() + 12, n);
    filled += n;
  }
  read(full.data(), full.size());
  return 0;
}
