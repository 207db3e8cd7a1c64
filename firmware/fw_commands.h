/*
 * The command protocol on the UART: text lines in, reply frames out
 * (telemetry.h, type 'R'), so that replies never corrupt the telemetry
 * stream.
 *
 * A line is at most CMD_LINE_MAX bytes of printable ASCII ended by '\n'
 * ('\r' is ignored); tokens are separated by spaces. A number is decimal
 * ("-1.12", "5e-3") or the IEEE-754 bits of a float written 0x and 8 hex
 * digits ("0x3f800000" is 1.0), which loads a value bit for bit.
 *
 *   mode off | mode step A_Nm DUR_s | mode chirp A_Nm F0_Hz F1_Hz DUR_s
 *   mode prbs A_Nm BIT_s DUR_s | mode hold PHI_rad [W_radps]
 *                   arm a servo mode (does not move the servo)
 *   start           run the armed mode          stop   servo off now
 *   release         start the shadow model at the measured angle now
 *   reset           clear latched faults, restart the estimate, servo off
 *   preset NAME     load a preset into the staging parameter set
 *   param KEY VALUE set one field of the staging set (param_keys.h)
 *   commit          validate the staging set (model_params_validate at the
 *                   control step) and make it active; servo must be off
 *   lookahead H_s [STRIDE]   look-ahead horizon and integration stride
 *   decimate N      one telemetry frame every N ticks
 *   save            write the active set to flash (param_store.h); servo
 *                   must be off; the board freezes for up to half a second
 *   status | counters        query
 *
 * Replies: "ok NAME ..." or "err CODE NAME: detail" (CODE as below).
 * The parser is a pure function of the line; it never writes outside the
 * structs it is given. Context: main loop.
 */
#ifndef FIRMWARE_FW_COMMANDS_H
#define FIRMWARE_FW_COMMANDS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "servo.h"

#define CMD_LINE_MAX 96u
/* The longest parameter key, "effect.measurement_delay_s", is 26. */
#define CMD_NAME_MAX 31u

/* Negative codes of command_parse() and of the app's replies. */
enum command_error {
    CMD_OK = 0,
    CMD_EUNKNOWN = -1,  /* unknown command or sub-mode */
    CMD_EARGS = -2,     /* wrong number of arguments */
    CMD_ENUMBER = -3,   /* an argument is not a number */
    CMD_ERANGE = -4,    /* a value outside its allowed range */
    CMD_ETOOLONG = -5,  /* line longer than CMD_LINE_MAX */
    CMD_EBADCHAR = -6,  /* a byte that is not printable ASCII */
    CMD_EBUSY = -7,     /* not now: servo running */
    CMD_EPARAMS = -8,   /* the parameter set failed validation */
    CMD_EKEY = -9,      /* unknown parameter key */
    CMD_EFAULT = -10,   /* a latched fault forbids it: reset first */
    CMD_EEMPTY = -11,   /* empty line */
    CMD_EFLASH = -12,   /* the parameter store could not be written */
    CMD_ELOST = -13,    /* bytes of the line were lost in reception: discarded whole */
};

typedef enum {
    CMD_MODE,
    CMD_START,
    CMD_STOP,
    CMD_RELEASE,
    CMD_RESET,
    CMD_PRESET,
    CMD_PARAM,
    CMD_COMMIT,
    CMD_LOOKAHEAD,
    CMD_DECIMATE,
    CMD_STATUS,
    CMD_COUNTERS,
    CMD_SAVE,
} command_kind;

/* Bounds the parser checks arguments against. */
typedef struct {
    float torque_limit_Nm;
    float control_hz;
    float phi_min_rad, phi_max_rad; /* the rig's angle limits: a hold setpoint stays inside */
} command_limits;

typedef struct {
    command_kind kind;
    servo_command servo;        /* mode */
    char name[CMD_NAME_MAX + 1];/* preset NAME, param KEY (terminated) */
    size_t name_len;
    double value;               /* param VALUE, lookahead H_s */
    uint32_t count;             /* lookahead STRIDE, decimate N */
} command;

/* Parse one line (len bytes, no '\n'). Returns 0 or a negative
 * enum command_error; *out is meaningful only on 0. */
int command_parse(const char *line, size_t len, const command_limits *lim, command *out);

/* Short name of an error code, e.g. "unknown". */
const char *command_error_name(int code);

/* Assemble lines from received bytes, bounded. */
typedef struct {
    char buf[CMD_LINE_MAX];
    size_t len;
    bool overflow; /* the line outgrew buf: discarded up to its '\n' */
    bool bad_char;
    uint32_t lost; /* HAL_UART_RX_* causes of bytes lost inside the line: discarded */
} line_buffer;

void line_buffer_init(line_buffer *lb);

/*
 * Add one byte. Returns true when it ended a line: then *status is 0 and
 * buf[0..len) holds it, or CMD_ELOST / CMD_ETOOLONG / CMD_EBADCHAR; the
 * caller handles it and calls line_buffer_clear().
 */
bool line_buffer_push(line_buffer *lb, uint8_t byte, int *status);

void line_buffer_clear(line_buffer *lb);

#endif
