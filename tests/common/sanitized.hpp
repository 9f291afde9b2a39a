#pragma once
// The sanitizer job (scripts/sanitize.sh) runs the whole quick suite built with AddressSanitizer,
// LeakSanitizer and UndefinedBehaviorSanitizer. Those find memory errors, leaks and undefined
// behaviour, which a code path shows the first time it runs; they make a test 7 to 65 times
// slower. The tests that repeat one path many times over for a number (thousands of random pairs
// per variant, 72 fits for a coverage rate, four roughnesses of one shader, whole MERL grids)
// take a smaller size there, still through every path; the Release job runs every one of them at
// full size and holds the numbers. The README's "Sanitizers" section lists them.
namespace brdfkit::test_support {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace brdfkit::test_support
