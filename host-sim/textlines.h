/* Line-oriented text input shared by the host readers: splitting a buffer
 * into lines, trimming blanks, and quoting input safely in messages. */
#ifndef HOST_SIM_TEXTLINES_H
#define HOST_SIM_TEXTLINES_H

#include <stdarg.h>
#include <stddef.h>

/*
 * The next line of text[0..len) from *pos: sets *line and *line_len (no
 * '\n', no trailing '\r') and advances *pos past the newline. The last line
 * may lack its newline. Returns 0 at the end of the text, else 1.
 */
int text_next_line(const char *text, size_t len, size_t *pos, const char **line,
                   size_t *line_len);

/* Drop spaces and tabs at both ends. */
void text_trim(const char **s, size_t *len);

/* s[0..len) equals the NUL-terminated word. */
int text_equals(const char *s, size_t len, const char *word);

#define TEXT_EXCERPT_LEN 40u

/* At most 32 bytes of s fit for a message: non-printables as '?', "..."
 * after a cut. Returns out. */
const char *text_excerpt(const char *s, size_t len, char out[TEXT_EXCERPT_LEN]);

/*
 * err = "name:line: reason" ("name: reason" for line 0), reason from fmt:
 * when it does not fit cap, the name loses its middle ("...") and never
 * the line or the reason (a reason itself is cut to half of cap).
 */
void text_diag(char *err, size_t cap, const char *name, size_t line, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
void text_vdiag(char *err, size_t cap, const char *name, size_t line, const char *fmt,
                va_list ap);

#endif
