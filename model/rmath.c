/* Out-of-line sine and cosine for the callers off the hot path (rmath.h). */
#include "rmath.h"

#ifndef MODEL_REAL_DOUBLE

float rm_sin(float x)
{
    float s;
    float c;
    rm_sincos(x, &s, &c);
    return s;
}

float rm_cos(float x)
{
    float s;
    float c;
    rm_sincos(x, &s, &c);
    return c;
}

#endif
