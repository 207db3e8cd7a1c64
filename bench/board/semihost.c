#include "semihost.h"

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUN_TIME_ERROR 0x20023u

static uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write(const char *text)
{
    semihost_call(SYS_WRITE0, text);
}

void semihost_write_u32(uint32_t v)
{
    char buf[11];
    char *p = &buf[sizeof buf - 1u];
    *p = '\0';
    do {
        *--p = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    semihost_write(p);
}

void semihost_write_ratio(uint64_t num, uint64_t den)
{
    const uint64_t hundredths = (num * 100u + den / 2u) / den;
    const uint32_t frac = (uint32_t)(hundredths % 100u);
    semihost_write_u32((uint32_t)(hundredths / 100u));
    semihost_write(frac < 10u ? ".0" : ".");
    semihost_write_u32(frac);
}

void semihost_exit(int status)
{
    /* AArch32: the reason code itself is the argument. */
    semihost_call(SYS_EXIT, (const void *)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                         : ADP_STOPPED_RUN_TIME_ERROR));
    for (;;) {
    }
}
