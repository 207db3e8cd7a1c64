#include "semihost.h"

enum {
    SYS_OPEN = 0x01,
    SYS_CLOSE = 0x02,
    SYS_WRITE0 = 0x04,
    SYS_READ = 0x06,
    SYS_GET_CMDLINE = 0x15,
    SYS_EXIT_EXTENDED = 0x20,
};
#define OPEN_MODE_RB 1u /* fopen mode "rb" */
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static int32_t call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

static size_t length(const char *s)
{
    size_t n = 0;
    while (s[n] != '\0') {
        ++n;
    }
    return n;
}

int32_t semihost_open_read(const char *path)
{
    const uint32_t block[3] = {(uint32_t)(uintptr_t)path, OPEN_MODE_RB, (uint32_t)length(path)};
    return call(SYS_OPEN, block);
}

size_t semihost_read(int32_t handle, void *buf, size_t len)
{
    /* buf is where the host writes: it is not read here. */
    /* cppcheck-suppress ctuuninitvar */
    const uint32_t block[3] = {(uint32_t)handle, (uint32_t)(uintptr_t)buf, (uint32_t)len};
    const int32_t not_read = call(SYS_READ, block);
    if (not_read < 0 || (size_t)not_read > len) {
        return 0;
    }
    return len - (size_t)not_read;
}

void semihost_close(int32_t handle)
{
    const uint32_t block[1] = {(uint32_t)handle};
    (void)call(SYS_CLOSE, block);
}

int semihost_cmdline(char *buf, size_t cap)
{
    uint32_t block[2] = {(uint32_t)(uintptr_t)buf, (uint32_t)cap};
    if (cap == 0u || call(SYS_GET_CMDLINE, block) != 0) {
        return -1;
    }
    buf[block[1] < cap ? block[1] : cap - 1u] = '\0';
    return 0;
}

void semihost_write0(const char *text)
{
    (void)call(SYS_WRITE0, text);
}

void semihost_write_uint(uint32_t value)
{
    char text[11];
    char *p = &text[sizeof text - 1u];
    *p = '\0';
    do {
        *--p = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0u);
    semihost_write0(p);
}

void semihost_write_hex32(uint32_t value)
{
    char text[9];
    for (unsigned i = 0u; i < 8u; ++i) {
        text[i] = "0123456789abcdef"[(value >> (28u - 4u * i)) & 0xFu];
    }
    text[8] = '\0';
    semihost_write0(text);
}

_Noreturn void semihost_exit(uint32_t status)
{
    const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, status};
    for (;;) {
        (void)call(SYS_EXIT_EXTENDED, block);
    }
}
