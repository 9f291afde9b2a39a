// measured::check_nbrdf_sidecar: a Neural-BRDF network's Keras architecture (<name>.json), read
// in this process with brdfkit's own JSON reader (core::load_json) and checked key by key.
// Whatever the file, it returns (the 6-21-21-3 architecture) or throws InputError; a crash, a
// stack overflow in nlohmann's recursion, a sanitizer report or another exception is a finding.
#include <cstddef>
#include <cstdint>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/nbrdf.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace brdfkit;
  try {
    measured::check_nbrdf_sidecar(fuzz::write_input("input.json", data, size));
  } catch (const core::InputError&) {
  }
  return 0;
}
