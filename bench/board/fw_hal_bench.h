/* The bench HAL's inputs and outputs (fw_hal_bench.c). */
#ifndef BENCH_FW_HAL_BENCH_H
#define BENCH_FW_HAL_BENCH_H

#include <stdint.h>

extern volatile uint16_t bench_encoder_raw;
void bench_uart_drain(void);

#endif
