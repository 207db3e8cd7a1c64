/*
 * The board's reply text (docs/protocol.md, firmware/reply.h) as the
 * console reads it: "ok NAME ..." or "err CODE NAME: what [detail] | LINE",
 * and the read-back of "ok param KEY 0xBITS". Pure: no I/O, any bytes in.
 */
#ifndef HOST_SIM_CONSOLE_REPLY_H
#define HOST_SIM_CONSOLE_REPLY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define CONSOLE_REPLY_WORD_MAX 31u

typedef struct {
    bool ok;                              /* "ok ...", else "err ..." */
    char name[CONSOLE_REPLY_WORD_MAX + 1];/* ok: the command's name; err: the code's name */
    int code;                             /* err: the negative code; ok: 0 */
    bool has_param;                       /* "ok param KEY 0xBITS" */
    char key[CONSOLE_REPLY_WORD_MAX + 1];
    uint32_t bits;
    const char *refused;                  /* err: the echoed line, inside text, or NULL */
    size_t refused_len;
} console_reply;

/* Parse len bytes of text. Returns 0, or -1 when they are not a reply of
 * that form (then *r is meaningless). */
int console_reply_parse(const char *text, size_t len, console_reply *r);

#endif
