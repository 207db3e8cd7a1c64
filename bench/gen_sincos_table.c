/*
 * Prints the sine/cosine table of model/rmath.c: sin and cos of i/32 for
 * i = -RM_SINCOS_HALF .. RM_SINCOS_HALF, computed in long double and
 * rounded once to float, as C literals.
 *   cc -O2 bench/gen_sincos_table.c -lm && ./a.out
 */
#include <math.h>
#include <stdio.h>

#define HALF 128 /* RM_SINCOS_HALF in model/rmath.h: |x| <= 4 */

int main(void)
{
    for (int i = -HALF; i <= HALF; ++i) {
        const long double x = (long double)i / 32.0L;
        printf("    {%.9ef, %.9ef},\n", (double)(float)sinl(x), (double)(float)cosl(x));
    }
    return 0;
}
