/*
 * The rig-log reader on arbitrary bytes. Every input is either rejected
 * with "name:line: reason" (or "name: reason") and an empty log, or
 * accepted as a log whose numbers are all finite, whose time runs strictly
 * forward, and whose rate is positive.
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "riglog.h"

const char fuzz_target_name[] = "riglog";

#define NAME "fuzz.csv"

static void accepted(const riglog *log)
{
    FUZZ_REQUIRE(log->n >= 1);
    FUZZ_REQUIRE(log->t_s != NULL && log->phi_rad != NULL && log->u_Nm != NULL);
    FUZZ_REQUIRE(isfinite(log->sample_hz) && log->sample_hz > 0.0);
    FUZZ_REQUIRE(log->encoder_cpr >= 0);
    for (size_t i = 0; i < log->n; ++i) {
        FUZZ_REQUIRE(isfinite(log->t_s[i]));
        FUZZ_REQUIRE(isfinite(log->phi_rad[i]));
        FUZZ_REQUIRE(isfinite(log->u_Nm[i]));
        if (i > 0) {
            FUZZ_REQUIRE(log->t_s[i] > log->t_s[i - 1]);
        }
    }
}

static void rejected(const riglog *log, const char *err)
{
    FUZZ_REQUIRE(memchr(err, '\0', RIGLOG_ERR_LEN) != NULL);
    FUZZ_REQUIRE(strncmp(err, NAME ":", strlen(NAME ":")) == 0);
    /* a reason after the location */
    const char *reason = strstr(err, ": ");
    FUZZ_REQUIRE(reason != NULL && reason[2] != '\0');
    FUZZ_REQUIRE(log->n == 0 && log->t_s == NULL && log->phi_rad == NULL && log->u_Nm == NULL);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    riglog log;
    char err[RIGLOG_ERR_LEN];
    memset(err, 'x', sizeof err);
    const int rc = riglog_parse(NAME, (const char *)data, size, &log, err);
    FUZZ_REQUIRE(rc == 0 || rc == -1);
    if (rc == 0) {
        accepted(&log);
    } else {
        rejected(&log, err);
    }
    riglog_free(&log);
    return 0;
}
