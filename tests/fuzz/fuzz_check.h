#pragma once
// The fuzz targets' oracle: a property that must hold for every input. A
// violation prints what was wrong and aborts, which libFuzzer reports as a
// crash with the input saved, and the corpus replay as a failed test.

#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond, what)                                                          \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            std::fprintf(stderr, "%s:%d: fuzz check failed: %s: %s\n", __FILE__, __LINE__, \
                         #cond, what);                                                  \
            std::abort();                                                               \
        }                                                                               \
    } while (0)
