// Counting heap allocations in a test: the executable's malloc interposes the C library's
// (glibc), and operator new and Eigen's aligned_malloc both end there; g_mallocs counts the calls
// while g_count_mallocs is set. Include it in one file per test executable (it defines malloc).
// Under AddressSanitizer, which owns malloc, nothing is interposed and kCountsMallocs is false,
// so the allocation tests skip (make sanitize).
#pragma once

#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define TURNLAB_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TURNLAB_TEST_ASAN 1
#endif
#endif

namespace turnlab::testing {
inline bool g_count_mallocs = false;
inline long g_mallocs = 0;
#ifdef TURNLAB_TEST_ASAN
inline constexpr bool kCountsMallocs = false;
#else
inline constexpr bool kCountsMallocs = true;
#endif
}  // namespace turnlab::testing

#ifndef TURNLAB_TEST_ASAN
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (turnlab::testing::g_count_mallocs) ++turnlab::testing::g_mallocs;
  return __libc_malloc(size);
}
#endif
