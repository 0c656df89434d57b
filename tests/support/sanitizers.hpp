#pragma once
// Whether this test build runs under a sanitizer that owns malloc
// (AddressSanitizer: the CI's second pass, clang -O1 with Eigen's assertions
// on; ThreadSanitizer, MemorySanitizer). There the algorithms run many times
// slower than in Release, so tests whose point is a convergence or a long
// simulated time run a smaller load: the same code paths with fewer samples,
// cells or steps; the Release pass runs the full load and asserts the full
// result. MODYN_TEST_SANITIZED is the same as a macro, for #if.

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MODYN_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define MODYN_TEST_SANITIZED 1
#endif
#endif
#ifndef MODYN_TEST_SANITIZED
#define MODYN_TEST_SANITIZED 0
#endif

namespace modyn::test {

inline constexpr bool kUnderSanitizers = MODYN_TEST_SANITIZED != 0;

// `release` in a Release test build, `sanitized` under the sanitizers.
template <class T>
constexpr T releaseOr(T release, T sanitized) {
  return kUnderSanitizers ? sanitized : release;
}

}  // namespace modyn::test
