// The interface between tools::read_image (image_io.cpp) and the OpenImageIO reader it loads at
// its first call (image_reader_module.cpp, built as a module). Both sides are built together, by
// the same compiler, so C++ types cross; exceptions do not (the module reports them here).
#pragma once

#include <string>
#include <vector>

namespace brdfkit::tools::detail {

struct ImageReadResult {
  bool ok = false;
  int width = 0, height = 0;
  std::vector<float> rgb;      // width x height x 3, linear
  std::string field, message;  // when !ok: what core::InputError names
};

using ReadImageFn = void (*)(const char* file, ImageReadResult* result);
// the module's one exported symbol; the suffix changes with ImageReadResult
inline constexpr const char* kReadImageSymbol = "brdfkit_tools_read_image_v1";

}  // namespace brdfkit::tools::detail
