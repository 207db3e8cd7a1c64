/*
 * The model's number type.
 *
 * The board runs the model in float32. The same source compiled with
 * -DMODEL_REAL_DOUBLE gives the float64 reference that the tests use to bound
 * the float32 error. REAL_C() puts the right suffix on a literal, so nothing
 * silently becomes double on the board.
 */
#ifndef MODEL_REAL_H
#define MODEL_REAL_H

#ifdef MODEL_REAL_DOUBLE
typedef double real_t;
#define REAL_C(x) (x)
#else
typedef float real_t;
#define REAL_C(x) (x##f)
#endif

#endif
