#include "text_out.h"

void text_init(text_out *t)
{
    t->len = 0u;
    t->truncated = false;
}

static void put(text_out *t, char c)
{
    if (t->len < sizeof t->buf) {
        t->buf[t->len++] = c;
    } else {
        t->truncated = true;
    }
}

void text_str(text_out *t, const char *s)
{
    for (; *s != '\0'; ++s) {
        put(t, *s);
    }
}

void text_uint(text_out *t, uint32_t v)
{
    char digits[10];
    size_t n = 0u;
    do {
        digits[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    while (n > 0u) {
        put(t, digits[--n]);
    }
}

void text_int(text_out *t, int32_t v)
{
    if (v < 0) {
        put(t, '-');
        text_uint(t, 0u - (uint32_t)v);
    } else {
        text_uint(t, (uint32_t)v);
    }
}

void text_hex(text_out *t, uint32_t v)
{
    static const char hex[] = "0123456789abcdef";
    put(t, '0');
    put(t, 'x');
    for (int shift = 28; shift >= 0; shift -= 4) {
        put(t, hex[(v >> shift) & 0xFu]);
    }
}

void text_field_uint(text_out *t, const char *key, uint32_t v)
{
    put(t, ' ');
    text_str(t, key);
    put(t, '=');
    text_uint(t, v);
}
