#include "semihost.h"

enum {
    SH_SYS_WRITE0 = 0x04,
    SH_SYS_EXIT = 0x18,
    SH_EXIT_OK = 0x20026,    /* ADP_Stopped_ApplicationExit */
    SH_EXIT_ERROR = 0x20023, /* ADP_Stopped_RunTimeErrorUnknown */
};

static void sh_call(uint32_t operation, const void *argument)
{
    register uint32_t r0 __asm("r0") = operation;
    register const void *r1 __asm("r1") = argument;
    __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}

void sh_puts(const char *text)
{
    sh_call(SH_SYS_WRITE0, text);
}

void sh_put_u32(uint32_t v)
{
    char digits[11];
    unsigned i = sizeof digits - 1u;
    digits[i] = '\0';
    do {
        digits[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    sh_puts(&digits[i]);
}

void sh_put_hex32(uint32_t v)
{
    char digits[9];
    for (unsigned i = 0u; i < 8u; ++i) {
        digits[i] = "0123456789abcdef"[(v >> (28u - 4u * i)) & 0xFu];
    }
    digits[8] = '\0';
    sh_puts(digits);
}

void sh_exit(int status)
{
    /* 32-bit ARM: the reason code is the parameter itself. */
    sh_call(SH_SYS_EXIT, (const void *)(uintptr_t)(status == 0 ? SH_EXIT_OK : SH_EXIT_ERROR));
    for (;;) {
    }
}
