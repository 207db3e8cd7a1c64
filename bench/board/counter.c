#include "counter.h"

#include "semihost.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_ENABLE_CORE_CLOCK 0x5u

void counter_start(void)
{
    SYST_RVR = COUNTER_MASK;
    COUNTER_SYST_CVR = 0u;
    SYST_CSR = SYST_ENABLE_CORE_CLOCK;
}

/* num / den with two decimals, rounded. */
static void write_ratio(uint64_t num, uint64_t den)
{
    const uint64_t hundredths = (num * 100u + den / 2u) / den;
    const uint32_t frac = (uint32_t)(hundredths % 100u);
    semihost_write_uint((uint32_t)(hundredths / 100u));
    semihost_write0(frac < 10u ? ".0" : ".");
    semihost_write_uint(frac);
}

__attribute__((noinline)) static void nop_block(void)
{
    __asm volatile(".rept 50000\n\tnop\n\t.endr");
}

uint32_t counter_calibrate(void)
{
    uint32_t t0 = ticks_now();
    const uint32_t empty = ticks_since(t0);
    t0 = ticks_now();
    nop_block();
    const uint32_t with_nops = ticks_since(t0);
    /* nop_block also runs its bl and bx lr: two more instructions, small
     * enough against 50,000 to ignore. */
    const uint32_t calibration = with_nops - empty;
    semihost_write0("board: calibration ");
    semihost_write_uint(COUNTER_CALIBRATION_NOPS);
    semihost_write0(" nops = ");
    semihost_write_uint(calibration);
    semihost_write0(" SysTick ticks (");
    write_ratio((uint64_t)calibration * 1000u, COUNTER_CALIBRATION_NOPS);
    semihost_write0(" per 1000 instructions)\n");
    return calibration;
}

void counter_write_insns(uint32_t ticks, uint32_t count, uint32_t calibration)
{
    write_ratio((uint64_t)ticks * COUNTER_CALIBRATION_NOPS, (uint64_t)calibration * count);
}

void counter_write_figure(const char *what, uint32_t ticks, uint32_t count, uint32_t calibration)
{
    semihost_write0(what);
    counter_write_insns(ticks, count, calibration);
    semihost_write0("\n");
}
