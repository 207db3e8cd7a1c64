/*
 * Rig logs (docs/model.md, "Rig log format"): reading with errors that
 * name the file, line and reason, and writing.
 *
 * Host only: the arrays are on the heap and owned by the riglog.
 */
#ifndef HOST_SIM_RIGLOG_H
#define HOST_SIM_RIGLOG_H

#include <stddef.h>
#include <stdint.h>

/* Longest diagnostic: "path:line: reason". */
#define RIGLOG_ERR_LEN 512

typedef struct {
    size_t n;            /* samples */
    double sample_hz;    /* from the sample_hz metadata, else 1 / dt of t_s */
    long encoder_cpr;    /* counts per revolution, 0 when the log has phi_rad */
    double sigma0_rad;   /* metadata, NAN when absent */
    double u_inf_mps;    /* metadata, NAN when absent */
    double *t_s;         /* [n] */
    double *phi_rad;     /* [n], enc_counts converted with encoder_cpr */
    double *u_Nm;        /* [n], zero when the column is absent */
} riglog;

/*
 * Read path into *log. Returns 0, or -1 with err holding
 * "path:line: reason" (or "path: reason") and *log empty.
 */
int riglog_read(const char *path, riglog *log, char err[RIGLOG_ERR_LEN]);

/* Parse a whole log held in memory; name is used in diagnostics. */
int riglog_parse(const char *name, const char *text, size_t len, riglog *log,
                 char err[RIGLOG_ERR_LEN]);

/*
 * Write *log to path through a temporary file renamed into place. With
 * encoder_cpr > 0 the angle is written as enc_counts (rounded), else as
 * phi_rad. Returns 0 or -1 with err set (no samples, sample_hz not
 * positive, a non-finite sample, or an I/O error; nothing is left behind).
 */
int riglog_write(const char *path, const riglog *log, char err[RIGLOG_ERR_LEN]);

/* Allocate the arrays for n samples, zeroed; 0 or -1 (out of memory).
 * The metadata starts cleared (sample_hz 0, encoder_cpr 0, sigma0_rad and
 * u_inf_mps NAN): set sample_hz before riglog_write. */
int riglog_alloc(riglog *log, size_t n);

void riglog_free(riglog *log);

/*
 * The angles as whole encoder counts (rounded) into counts[log->n]; 0, or
 * -1 with err "name: sample K (t = T s): ..." when an angle is not finite
 * or its count does not fit the board's 32-bit position.
 */
int riglog_counts(const char *name, const riglog *log, double counts_per_rad, int32_t *counts,
                  char err[RIGLOG_ERR_LEN]);

#endif
