/*
 * Bounded text building for command replies, without printf (not linked
 * into the firmware): what does not fit is cut off and `truncated` says so.
 * Floats are written as their bits with text_hex (0x3f800000), exact and
 * what the command parser reads back. Context: main loop.
 */
#ifndef FIRMWARE_TEXT_OUT_H
#define FIRMWARE_TEXT_OUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* The longest reply (status with every field at its longest, 282 bytes:
 * tests/test_fw_commands.c) with room; reply_send cuts a text longer than
 * a frame into frames. */
#define TEXT_OUT_MAX 300u

typedef struct {
    char buf[TEXT_OUT_MAX];
    size_t len;
    bool truncated;
} text_out;

void text_init(text_out *t);
void text_str(text_out *t, const char *s);
void text_uint(text_out *t, uint32_t v);
void text_int(text_out *t, int32_t v);
void text_hex(text_out *t, uint32_t v);  /* 0x and 8 digits */
/* " key=value" */
void text_field_uint(text_out *t, const char *key, uint32_t v);

#endif
