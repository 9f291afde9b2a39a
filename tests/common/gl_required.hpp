// Tests that need a headless GL context: without one they skip, unless BRDFKIT_REQUIRE_GL=1
// (CI sets it in .ci/run), where a missing context is a failure, so that a machine without Mesa
// cannot turn the GL tests into a green run that proved nothing.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace brdfkit::test_support {

/// 0 unset or "0", 1 for "1"; -1 for any other value (a typo must not switch the check off).
inline int gl_required() {
  const char* v = std::getenv("BRDFKIT_REQUIRE_GL");
  if (!v || std::string(v).empty() || std::string(v) == "0") return 0;
  return std::string(v) == "1" ? 1 : -1;
}

}  // namespace brdfkit::test_support

/// Leaves the current function when `ctx` is null: a skip, or a fatal failure under
/// BRDFKIT_REQUIRE_GL=1. `what` says which context and why there is none.
#define BRDFKIT_REQUIRE_CONTEXT(ctx, what)                                                         \
  do {                                                                                             \
    if (!(ctx)) {                                                                                  \
      const int bk_required = ::brdfkit::test_support::gl_required();                              \
      if (bk_required < 0)                                                                         \
        FAIL() << "BRDFKIT_REQUIRE_GL must be 0 or 1, not \"" << std::getenv("BRDFKIT_REQUIRE_GL") \
               << "\"";                                                                            \
      if (bk_required > 0)                                                                         \
        FAIL() << "BRDFKIT_REQUIRE_GL=1 and no headless GL context: " << (what);                   \
      GTEST_SKIP() << "no headless GL context: " << (what)                                         \
                   << " (install libegl-mesa0 libgl1-mesa-dri libosmesa6)";                        \
    }                                                                                              \
  } while (0)
