#pragma once
// Whether this test build runs under AddressSanitizer (the CI's second pass:
// clang -O1 with Eigen's assertions on, where the algorithms run 50 to 200
// times slower than in Release). Tests whose point is a convergence or a long
// simulated time, which take minutes there, run a smaller load under the
// sanitizers: the same code paths with fewer samples, cells or steps; the
// Release pass runs the full load and asserts the full result.

namespace modyn::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderSanitizers = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kUnderSanitizers = true;
#else
inline constexpr bool kUnderSanitizers = false;
#endif
#else
inline constexpr bool kUnderSanitizers = false;
#endif

// `release` in a Release test build, `sanitized` under the sanitizers.
template <class T>
constexpr T releaseOr(T release, T sanitized) {
  return kUnderSanitizers ? sanitized : release;
}

}  // namespace modyn::test
