// owen_scramble() (random.hpp) over an array, on the CPU's widest integer lanes (owen_lanes.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace brdfkit::montecarlo::detail {

/// out[i] = owen_scramble(in[i], seed) for i < n, bit for bit.
void owen_scramble_lanes(const std::uint32_t* in, std::uint32_t* out, std::size_t n,
                         std::uint32_t seed);

}  // namespace brdfkit::montecarlo::detail
