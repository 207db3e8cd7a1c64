/*
 * The console's reply parser (host-sim/console_reply.c) on arbitrary bytes:
 * it accepts or refuses, never reads outside the text; what it accepts is
 * of the reply's form: an "ok" has a name, a param read-back a key and the
 * bits that the text spells; an "err" a negative code, and an echoed line
 * that lies inside the text after " | ".
 */
#include <stdio.h>
#include <string.h>

#include "console_reply.h"
#include "fuzz.h"

const char fuzz_target_name[] = "console_reply";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* A private copy of exactly size bytes: ASan sees any read past it. */
    char text[256];
    if (size > sizeof text) {
        size = sizeof text;
    }
    memcpy(text, data, size);
    console_reply r;
    if (console_reply_parse(text, size, &r) != 0) {
        return 0;
    }
    FUZZ_REQUIRE(r.name[0] != '\0' && strlen(r.name) <= CONSOLE_REPLY_WORD_MAX);
    FUZZ_REQUIRE(strchr(r.name, ' ') == NULL);
    if (r.ok) {
        FUZZ_REQUIRE(size >= 3u && memcmp(text, "ok ", 3u) == 0 && r.code == 0);
        FUZZ_REQUIRE(r.refused == NULL);
        if (r.has_param) {
            char expect[80];
            const int n = snprintf(expect, sizeof expect, "ok param %s 0x%08x", r.key,
                                   (unsigned)r.bits);
            FUZZ_REQUIRE(n > 0 && (size_t)n == size && memcmp(expect, text, size) == 0);
        }
    } else {
        FUZZ_REQUIRE(size >= 4u && memcmp(text, "err ", 4u) == 0 && r.code < 0);
        FUZZ_REQUIRE(!r.has_param);
        if (r.refused != NULL) {
            FUZZ_REQUIRE(r.refused >= text + 3 && r.refused <= text + size);
            FUZZ_REQUIRE(r.refused + r.refused_len == text + size);
            FUZZ_REQUIRE(memcmp(r.refused - 3, " | ", 3u) == 0);
        }
    }
    return 0;
}
