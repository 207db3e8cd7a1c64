#include "delay_line.h"

void delay_line_reset(model_delay_line *d, real_t value)
{
    for (uint32_t i = 0u; i < MODEL_DELAY_CAPACITY; ++i) {
        d->sample[i] = value;
    }
    d->newest = 0u;
}
