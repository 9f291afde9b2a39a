// measured::read_nbrdf: a Neural-BRDF network's Keras weights (HDF5). The file is parsed by
// Debian's libhdf5 (not instrumented) in a child process that read_nbrdf forks, because libhdf5
// faults on some damaged files (tests/data/fuzz/nbrdf/). What this target proves is the
// caller's side: whatever the file, read_nbrdf returns finite weights or throws InputError, and
// neither crashes nor leaks in the calling process. The coverage the child gathers does not
// reach libFuzzer, so the search is guided by the parent's branches only (the reply's checks),
// close to mutating the seeds blindly. The input is written as input.h5 with no input.json
// beside it: the architecture sidecar (JSON, parsed by nlohmann as in the material target) is
// not read.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/nbrdf.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace brdfkit;
  try {
    const measured::NeuralBrdf net =
        measured::read_nbrdf(fuzz::write_input("input.h5", data, size));
    const measured::NbrdfWeights& w = net.weights();
    auto finite = [](const auto& a) {
      for (float v : a)
        if (!std::isfinite(v)) return false;
      return true;
    };
    fuzz::require(finite(w.w1) && finite(w.b1) && finite(w.w2) && finite(w.b2) && finite(w.w3) &&
                      finite(w.b3),
                  "every weight read is finite");
    // the network's output for finite weights is >= 0 (clamped), maybe +inf (exp overflow), never
    // NaN; at or below the horizon it is 0
    const Vec3<double> wi(0.3, 0.1, std::sqrt(1 - 0.1)), wo(-0.5, 0.2, std::sqrt(1 - 0.29));
    const Rgb<double> f = net.eval(wi, wo);
    for (int c = 0; c < 3; ++c) fuzz::require(!std::isnan(f[c]) && f[c] >= 0, "eval() >= 0");
    const Rgb<double> below = net.eval(Vec3<double>(0.6, 0, -0.8), wo);
    fuzz::require(below.x == 0 && below.y == 0 && below.z == 0, "eval() below the horizon is 0");
  } catch (const core::InputError&) {
  }
  return 0;
}
