/*
 * The model's own elementary functions.
 *
 * newlib and glibc round sinf/cosf/atanf differently (up to 1 ULP), which
 * would make the board and the host diverge bit by bit. These are written
 * here with + - * / and sqrt only, which IEEE 754 defines exactly, so the
 * float32 build gives the same bits on the Cortex-M4F and on x86-64.
 *
 * Error against the float64 functions (tests/test_rmath.c measures it):
 *   rm_sin, rm_cos  |err| <= 2.4e-7 for |x| <= 8
 *   rm_atan         |err| <= 2.4e-7 for all finite x
 * The float64 build forwards to the C library: it is the reference.
 *
 * Context: pure functions, callable from any context that may use the FPU.
 */
#ifndef MODEL_RMATH_H
#define MODEL_RMATH_H

#include "real.h"

#ifdef MODEL_REAL_DOUBLE
#include <math.h>
static inline real_t rm_sin(real_t x) { return sin(x); }
static inline real_t rm_cos(real_t x) { return cos(x); }
static inline real_t rm_atan(real_t x) { return atan(x); }
static inline real_t rm_sqrt(real_t x) { return sqrt(x); }
static inline int rm_isfinite(real_t x) { return isfinite(x); }
#else
#include <math.h>
real_t rm_sin(real_t x);
real_t rm_cos(real_t x);
real_t rm_atan(real_t x);
/* sqrtf is correctly rounded by IEEE 754; with -fno-math-errno it is one
 * VSQRT.F32 on the M4F and one SQRTSS on x86-64. */
static inline real_t rm_sqrt(real_t x) { return sqrtf(x); }
static inline int rm_isfinite(real_t x) { return isfinite(x); }
#endif

#endif
