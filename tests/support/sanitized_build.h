// Whether this test binary is built with a sanitizer: GCC says so with __SANITIZE_ADDRESS__ / __SANITIZE_THREAD__,
// clang only through __has_feature. Such builds reserve terabytes of shadow memory up front, so their servers
// cannot run under an address-space cap, and they run several times slower.
#ifndef SGPLAN_TESTS_SUPPORT_SANITIZED_BUILD_H_
#define SGPLAN_TESTS_SUPPORT_SANITIZED_BUILD_H_

namespace sgplan::testing {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
#else
inline constexpr bool kSanitizedBuild = false;
#endif

}  // namespace sgplan::testing

#endif  // SGPLAN_TESTS_SUPPORT_SANITIZED_BUILD_H_
