#include "cobs.h"

size_t cobs_encode_I(const uint8_t *in, size_t len, uint8_t *out)
{
    size_t code_at = 0u;
    size_t n = 1u;
    uint8_t code = 1u;
    for (size_t i = 0u; i < len; ++i) {
        if (in[i] == 0u) {
            out[code_at] = code;
            code_at = n++;
            code = 1u;
            continue;
        }
        out[n++] = in[i];
        code++;
        if (code == 0xFFu) {
            out[code_at] = code;
            code_at = n++;
            code = 1u;
        }
    }
    out[code_at] = code;
    return n;
}

long cobs_decode_I(const uint8_t *in, size_t len, uint8_t *out, size_t cap)
{
    size_t n = 0u;
    size_t i = 0u;
    while (i < len) {
        const uint8_t code = in[i++];
        if (code == 0u || (size_t)(code - 1u) > len - i) {
            return -1;
        }
        for (uint8_t k = 1u; k < code; ++k) {
            if (in[i] == 0u || n >= cap) {
                return -1;
            }
            out[n++] = in[i++];
        }
        /* A group shorter than 254 data bytes ended on a zero, unless it is
         * the last group. */
        if (code != 0xFFu && i < len) {
            if (n >= cap) {
                return -1;
            }
            out[n++] = 0u;
        }
    }
    return (long)n;
}
