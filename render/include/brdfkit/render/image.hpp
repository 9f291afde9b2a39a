// A float image: row 0 at the top, channels interleaved.
#pragma once

#include <cstddef>
#include <vector>

namespace brdfkit::render {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;

  Image() = default;
  Image(int w, int h, int c)
      : width(w), height(h), channels(c), data(static_cast<std::size_t>(w) * h * c, 0.0f) {}
  float* at(int x, int y) {
    return data.data() + (static_cast<std::size_t>(y) * width + x) * channels;
  }
  const float* at(int x, int y) const {
    return data.data() + (static_cast<std::size_t>(y) * width + x) * channels;
  }
  bool empty() const { return data.empty(); }
};

}  // namespace brdfkit::render
