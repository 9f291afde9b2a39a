// measured::read_nbrdf on a whole network: the weights (.h5, parsed by libhdf5 in the child that
// read_nbrdf forks) and the architecture sidecar beside them (.json, parsed in this process).
// The input is the .h5's bytes, then the line "#BRDFKIT-SIDECAR", then the .json's bytes (the
// seeds in fuzz/seeds/nbrdf_pair/ are the shipped networks so joined); without that line the
// whole input is the .h5 and no sidecar is there. Whatever the pair, read_nbrdf returns finite
// weights or throws InputError, and the network's output at two directions is finite and >= 0
// or an InputError (an overflowing network), never NaN.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/nbrdf.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace brdfkit;
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kMark = "\n#BRDFKIT-SIDECAR\n";
  const std::size_t at = all.find(kMark);
  const std::string_view h5 = all.substr(0, at), json = at == std::string_view::npos
                                                            ? std::string_view()
                                                            : all.substr(at + kMark.size());
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(h5.data());
  const std::filesystem::path net = fuzz::write_input("pair.h5", bytes, h5.size());
  std::error_code ec;
  std::filesystem::remove(fuzz::private_dir() / "pair.json", ec);
  if (at != std::string_view::npos)
    fuzz::write_input("pair.json", reinterpret_cast<const std::uint8_t*>(json.data()), json.size());
  try {
    const measured::NeuralBrdf n = measured::read_nbrdf(net);
    const Vec3<double> wi(0.3, 0.1, std::sqrt(1 - 0.1)), wo(-0.5, 0.2, std::sqrt(1 - 0.29));
    const Rgb<double> f = n.eval(wi, wo);
    for (int c = 0; c < 3; ++c)
      fuzz::require(std::isfinite(f[c]) && f[c] >= 0, "eval() is finite and >= 0");
  } catch (const core::InputError&) {
  }
  return 0;
}
