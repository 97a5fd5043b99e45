// Invariant checks for programmer bugs (never for bad input, which uses Result and
// Diagnostics). GLINT_CHECK is always on; GLINT_DCHECK only in debug builds (hot loops).
#pragma once

#include <cstdio>
#include <cstdlib>

#define GLINT_CHECK(cond)                                                              \
    do {                                                                               \
        if (!(cond)) {                                                                 \
            std::fprintf(stderr, "%s:%d: glint internal error: check failed: %s\n",    \
                         __FILE__, __LINE__, #cond);                                   \
            std::abort();                                                              \
        }                                                                              \
    } while (0)

#define GLINT_CHECK_OP(a, op, b)                                                       \
    do {                                                                               \
        if (!((a)op(b))) {                                                             \
            std::fprintf(stderr, "%s:%d: glint internal error: check failed: %s %s %s "  \
                         "(%lld vs %lld)\n", __FILE__, __LINE__, #a, #op, #b,          \
                         static_cast<long long>(a), static_cast<long long>(b));        \
            std::abort();                                                              \
        }                                                                              \
    } while (0)

#define GLINT_CHECK_EQ(a, b) GLINT_CHECK_OP(a, ==, b)
#define GLINT_CHECK_LT(a, b) GLINT_CHECK_OP(a, <, b)
#define GLINT_CHECK_LE(a, b) GLINT_CHECK_OP(a, <=, b)

#ifdef NDEBUG
#define GLINT_DCHECK(cond) \
    do {                   \
    } while (0)
#else
#define GLINT_DCHECK(cond) GLINT_CHECK(cond)
#endif
