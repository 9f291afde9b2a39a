// fit::ngan_names and fit::import_ngan_cook_torrance: bsdfbenchmark's .fit text (the Ngan et al.
// Cook-Torrance fits). Bad input must throw core::InputError; the first and the last material a
// file names import, in both conventions, or are refused with core::InputError (a value validate()
// rejects). (Each import reads the whole file again, so importing every name would cost n^2 lines.)
#include <cstddef>
#include <cstdint>

#include "brdfkit/core/error.hpp"
#include "brdfkit/fit/published.hpp"
#include "material_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace brdfkit;
  const auto file = fuzz::write_input("input.fit", data, size);
  try {
    const auto names = fit::ngan_names(file);
    fuzz::require(!names.empty(), "a file that was read names a material");
    for (const auto& name : {names.front(), names.back()}) {
      fuzz::require(!name.empty(), "names are not empty");
      for (bool as_published : {true, false}) {
        try {
          const Material m = fit::import_ngan_cook_torrance(file, name, as_published);
          fuzz::require(m.name == name, "the imported material has the name asked for");
          fuzz::check_material(m, file.string());
        } catch (const core::InputError&) {
        }
      }
    }
  } catch (const core::InputError&) {
  }
  return 0;
}
