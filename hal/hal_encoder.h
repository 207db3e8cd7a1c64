#ifndef HAL_ENCODER_H
#define HAL_ENCODER_H

#include <stdint.h>

/* Put the quadrature timer in encoder mode (x4 decoding), counter zero at
 * the angle the wing has now. Returns HAL_OK or a negative HAL_E* code. */
int hal_encoder_init(void);

/* The raw 16-bit hardware counter; it wraps, and firmware/encoder.c unwraps
 * it to a 32-bit position. Context: control tick (I). */
uint16_t hal_encoder_count_I(void);

#endif
