#pragma once
// The property check of the fuzz targets: prints what was violated and aborts, which
// libFuzzer reports as a crash (and saves the input), and which fails the corpus replay.

#include <cstdio>
#include <cstdlib>

#define SAFETWIST_FUZZ_CHECK(condition, ...)                                                    \
  do {                                                                                          \
    if (!(condition)) {                                                                         \
      std::fprintf(stderr, "%s:%d: property violated: %s\n  ", __FILE__, __LINE__, #condition); \
      std::fprintf(stderr, __VA_ARGS__);                                                        \
      std::fprintf(stderr, "\n");                                                               \
      std::fflush(stderr);                                                                      \
      std::abort();                                                                             \
    }                                                                                           \
  } while (false)
