#pragma once
// What the fuzz targets share: an invariant check that aborts (libFuzzer saves the input as a
// crash) with a message saying which invariant broke.

#include <cstdio>
#include <cstdlib>

#define MAGLEV_FUZZ_CHECK(condition, message)                                                \
  do {                                                                                       \
    if (!(condition)) {                                                                      \
      std::fprintf(stderr, "fuzz invariant broken: %s (%s at %s:%d)\n", message, #condition, \
                   __FILE__, __LINE__);                                                      \
      std::abort();                                                                          \
    }                                                                                        \
  } while (false)
