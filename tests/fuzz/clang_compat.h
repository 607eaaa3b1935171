/* Forced into the engine's sources in the fuzz build (-include): glibc's <complex.h> defines
 * CMPLX only for GCC (__GNUC_PREREQ (4, 7)), which clang 14 does not claim, so the engine's
 * CMPLX would be an undeclared function. clang has the same builtin as GCC. */
#ifndef WG_FUZZ_CLANG_COMPAT_H
#define WG_FUZZ_CLANG_COMPAT_H
#if defined(__clang__) && !defined(CMPLX)
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif
#endif
