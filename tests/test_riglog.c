/* The rig log reader and writer: accepted forms, every rejection with its
 * line, round trips through files, and chunk boundaries of the file reader. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "riglog.h"

static const double two_pi = 6.283185307179586;

/* Parse from an exact-size heap copy, so that ASan sees any read past len. */
static int parse(const char *text, riglog *log, char err[RIGLOG_ERR_LEN])
{
    const size_t len = strlen(text);
    char *copy = malloc(len ? len : 1);
    memcpy(copy, text, len);
    const int rc = riglog_parse("mem", copy, len, log, err);
    free(copy);
    return rc;
}

/* The text must be rejected with "mem:LINE: ..." naming `reason`. */
static void expect_error(const char *text, int line, const char *reason)
{
    riglog log;
    char err[RIGLOG_ERR_LEN] = "";
    if (!CHECK_EQ_INT(parse(text, &log, err), -1)) {
        riglog_free(&log);
    }
    char prefix[32];
    if (line > 0) {
        snprintf(prefix, sizeof prefix, "mem:%d: ", line);
    } else {
        snprintf(prefix, sizeof prefix, "mem: ");
    }
    if (!CHECK(strncmp(err, prefix, strlen(prefix)) == 0) || !CHECK(strstr(err, reason) != NULL)) {
        fprintf(stderr, "  wanted '%s...%s', got '%s'\n", prefix, reason, err);
    }
    CHECK(log.n == 0 && log.t_s == NULL && log.phi_rad == NULL && log.u_Nm == NULL);
}

static void test_encoder_log(void)
{
    riglog log;
    char err[RIGLOG_ERR_LEN];
    const char *text = "# rollrig-log 1\n# sample_hz=1000\n# encoder_cpr=16384\n"
                       "# sigma0_rad=0.523\n# u_inf_mps=91\nt_s,enc_counts,u_Nm\n"
                       "0.000,-2920,0\n0.001,-2919,0.25\n0.002,4096,-1.5e-2\n";
    CHECK_EQ_INT(parse(text, &log, err), 0);
    CHECK_EQ_INT(log.n, 3);
    CHECK_NEAR(log.sample_hz, 1000.0, 0.0);
    CHECK_EQ_INT(log.encoder_cpr, 16384);
    CHECK_NEAR(log.sigma0_rad, 0.523, 0.0);
    CHECK_NEAR(log.u_inf_mps, 91.0, 0.0);
    CHECK_NEAR(log.t_s[2], 0.002, 0.0);
    CHECK_NEAR(log.phi_rad[0], -2920.0 * two_pi / 16384.0, 1e-15);
    CHECK_NEAR(log.phi_rad[2], two_pi / 4.0, 1e-15);
    CHECK_NEAR(log.u_Nm[1], 0.25, 0.0);
    CHECK_NEAR(log.u_Nm[2], -0.015, 1e-18);
    riglog_free(&log);
}

static void test_phi_log_without_torque(void)
{
    riglog log;
    char err[RIGLOG_ERR_LEN];
    const char *text = "# rollrig-log 1\nphi_rad,t_s\n-1.12,10.000\n-1.11,10.002\n-1.1,10.004\n";
    CHECK_EQ_INT(parse(text, &log, err), 0);
    CHECK_EQ_INT(log.n, 3);
    CHECK_NEAR(log.sample_hz, 500.0, 1e-9);
    CHECK_EQ_INT(log.encoder_cpr, 0);
    CHECK(isnan(log.sigma0_rad) && isnan(log.u_inf_mps));
    CHECK_NEAR(log.phi_rad[1], -1.11, 0.0);
    CHECK_NEAR(log.t_s[0], 10.0, 0.0);
    CHECK(log.u_Nm[0] == 0.0 && log.u_Nm[2] == 0.0);
    riglog_free(&log);
}

/* CRLF, BOM, blanks around fields, unknown columns (even text) and
 * metadata, free comments, blank lines before the header and at the end,
 * and no newline after the last line. */
static void test_tolerated_forms(void)
{
    riglog log;
    char err[RIGLOG_ERR_LEN];
    const char *text = "\xEF\xBB\xBF# rollrig-log 1\r\n# operator=ann\r\n# free comment\r\n\r\n"
                       " t_s , mode, phi_rad ,u_Nm\r\n0.0, run ,0.5, 1\r\n0.01,run,0.25,2\r\n"
                       "0.02,stop,0.125,3\r\n\r\n";
    CHECK_EQ_INT(parse(text, &log, err), 0);
    CHECK_EQ_INT(log.n, 3);
    CHECK_NEAR(log.phi_rad[2], 0.125, 0.0);
    CHECK_NEAR(log.u_Nm[2], 3.0, 0.0);
    riglog_free(&log);

    CHECK_EQ_INT(parse("# rollrig-log 1\nt_s,phi_rad\n0,1\n0.5,2", &log, err), 0);
    CHECK_EQ_INT(log.n, 2);
    CHECK_NEAR(log.phi_rad[1], 2.0, 0.0);
    riglog_free(&log);

    CHECK_EQ_INT(parse("# rollrig-log 1\n# sample_hz=100\nt_s,phi_rad\n0,1\n", &log, err), 0);
    CHECK_EQ_INT(log.n, 1);
    riglog_free(&log);
}

static void test_structure_errors(void)
{
    expect_error("", 0, "empty file");
    expect_error("t_s,phi_rad\n0,1\n", 1, "first line must be '# rollrig-log 1'");
    expect_error("# rollrig-log 2\nt_s,phi_rad\n0,1\n0.1,1\n", 1, "version '2'");
    expect_error("# rollrig-log 1\n# sample_hz=1\n", 2, "before the header");
    expect_error("# rollrig-log 1\nphi_rad,u_Nm\n0,1\n", 2, "no t_s column");
    expect_error("# rollrig-log 1\nt_s,u_Nm\n0,1\n", 2, "no roll angle column");
    expect_error("# rollrig-log 1\n# encoder_cpr=4\nt_s,phi_rad,enc_counts\n0,1,1\n", 3,
                 "both phi_rad and enc_counts");
    expect_error("# rollrig-log 1\nt_s,phi_rad,t_s\n0,1,0\n", 2, "'t_s' appears twice");
    expect_error("# rollrig-log 1\nt_s,phi_rad,x,x\n0,1,0,0\n", 2, "'x' appears twice");
    expect_error("# rollrig-log 1\nt_s,,phi_rad\n0,1,0\n", 2, "column 2 of the header has no name");
    expect_error("# rollrig-log 1\nt_s,enc_counts\n0,1\n0.1,2\n", 2, "needs '# encoder_cpr=N'");
    expect_error("# rollrig-log 1\nt_s,phi_rad\n", 2, "no samples");
    expect_error("# rollrig-log 1\nt_s,phi_rad\n0,1\n", 3, "the rate is unknown");
    expect_error("# rollrig-log 1\nt_s,phi_rad\n0,1\n\n0.1,1\n", 4, "blank line inside the data");
    expect_error("# rollrig-log 1\nt_s,phi_rad\n0,1\n# note\n0.1,1\n", 4, "comment line after");
    expect_error("# rollrig-log 1\nt_s,phi_rad\n0,1\n0.1\n", 4, "1 fields, the header (line 2) has 2");
    expect_error("# rollrig-log 1\nt_s,phi_rad\n0,1\n0.1,1,7\n", 4, "3 fields");
}

/* strlen() stops at NUL, so the NUL case above needs an explicit length. */
static void test_nul_byte(void)
{
    static const char text[] = "# rollrig-log 1\nt_s,phi_rad\n0,1\n0.1,\0\n";
    riglog log;
    char err[RIGLOG_ERR_LEN];
    CHECK_EQ_INT(riglog_parse("mem", text, sizeof text - 1, &log, err), -1);
    CHECK(strncmp(err, "mem:4: NUL byte", 15) == 0);
}

static void test_metadata_errors(void)
{
    expect_error("# rollrig-log 1\n# encoder_cpr=0\nt_s,enc_counts\n0,1\n", 2, "encoder_cpr must be");
    expect_error("# rollrig-log 1\n# encoder_cpr=2.5\nt_s,enc_counts\n0,1\n", 2, "whole number");
    expect_error("# rollrig-log 1\n# encoder_cpr=lots\nt_s,enc_counts\n0,1\n", 2,
                 "encoder_cpr: 'lots' is not a decimal number");
    expect_error("# rollrig-log 1\n# sample_hz=-5\nt_s,phi_rad\n0,1\n", 2, "must be positive");
    expect_error("# rollrig-log 1\n# sample_hz=nan\nt_s,phi_rad\n0,1\n", 2, "not a decimal number");
    expect_error("# rollrig-log 1\n# sample_hz=10\n# sample_hz=10\nt_s,phi_rad\n0,1\n", 3,
                 "sample_hz given twice");
    expect_error("# rollrig-log 1\n# u_inf_mps=91\n# u_inf_mps=90\nt_s,phi_rad\n0,1\n", 3,
                 "u_inf_mps given twice");
    expect_error("# rollrig-log 1\n# sigma0_rad=\nt_s,phi_rad\n0,1\n", 2, "sigma0_rad");
}

static void test_field_errors(void)
{
    const char *head = "# rollrig-log 1\n# encoder_cpr=100\nt_s,enc_counts,u_Nm\n0,1,0\n";
    const struct {
        const char *row;
        const char *reason;
    } cases[] = {
        {"0.1,abc,0\n", "enc_counts: 'abc' is not a decimal number"},
        {"0.1,1.5,0\n", "enc_counts: '1.5' is not a whole number"},
        {"0.1,1,nan\n", "u_Nm: 'nan' is not a decimal number"},
        {"0.1,1,inf\n", "u_Nm: 'inf' is not a decimal number"},
        {"0.1,1,-INFINITY\n", "not a decimal number"},
        {"0.1,1,1e999\n", "u_Nm: '1e999' is number out of range"},
        {"0.1,1,0x10\n", "not a decimal number"},
        {"0.1,1,1e\n", "not a decimal number"},
        {"0.1,1,.\n", "not a decimal number"},
        {"0.1,1,\n", "u_Nm is empty"},
        {",1,0\n", "t_s is empty"},
        {"0.1,1,1 2\n", "'1 2' is not a decimal number"},
        {"0.1,1,0.00000000000000000000000000000000000000000000000000000000000000000001\n",
         "longer than 63"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char text[512];
        snprintf(text, sizeof text, "%s%s", head, cases[i].row);
        expect_error(text, 5, cases[i].reason);
    }
}

static void test_time_errors(void)
{
    const char *h = "# rollrig-log 1\nt_s,phi_rad\n";
    char text[512];
    snprintf(text, sizeof text, "%s0,0\n0.001,0\n0.001,0\n", h);
    expect_error(text, 5, "t_s = 0.001 does not increase");
    snprintf(text, sizeof text, "%s0,0\n0.002,0\n0.001,0\n", h);
    expect_error(text, 5, "does not increase");
    /* a dropped sample: the step doubles at that row */
    snprintf(text, sizeof text, "%s0,0\n0.001,0\n0.002,0\n0.004,0\n0.005,0\n0.006,0\n", h);
    expect_error(text, 6, "irregular time: step 0.002 s");
    /* sample_hz disagrees with the time column at the first step */
    snprintf(text, sizeof text, "# rollrig-log 1\n# sample_hz=500\nt_s,phi_rad\n0,0\n0.001,0\n");
    expect_error(text, 5, "1 / sample_hz is 0.002 s");
    /* 2 % jitter on one step fails, 0.5 % passes */
    snprintf(text, sizeof text, "%s0,0\n0.00102,0\n0.002,0\n0.003,0\n", h);
    expect_error(text, 4, "irregular time");
    riglog log;
    char err[RIGLOG_ERR_LEN];
    snprintf(text, sizeof text, "%s0,0\n0.001005,0\n0.002,0\n0.003,0\n", h);
    CHECK_EQ_INT(parse(text, &log, err), 0);
    riglog_free(&log);
}

/* A clock 0.8 % slow against sample_hz passes every step check (each step
 * is within 1 %) but drifts off the grid within two steps. */
static void test_time_drift(void)
{
    char text[4096] = "# rollrig-log 1\n# sample_hz=1000\nt_s,phi_rad\n";
    for (int i = 0; i < 10; ++i) {
        char row[64];
        snprintf(row, sizeof row, "%.7f,0\n", i * 0.001008);
        strcat(text, row);
    }
    expect_error(text, 6, "drifted from t0 + i dt");
}

/* Rates up to 20 kHz printed with 6 decimals, and 1 kHz with 3, read. */
static void test_time_rounding_accepted(void)
{
    const struct {
        double hz;
        int decimals;
    } cases[] = {{20000.0, 6}, {1024.0, 6}, {1000.0, 3}, {3000.0, 6}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        const size_t n = 5000;
        char *text = malloc(64 + n * 32);
        size_t len = (size_t)sprintf(text, "# rollrig-log 1\nt_s,phi_rad\n");
        for (size_t i = 0; i < n; ++i) {
            len += (size_t)sprintf(text + len, "%.*f,0\n", cases[c].decimals,
                                   (double)i / cases[c].hz);
        }
        riglog log;
        char err[RIGLOG_ERR_LEN] = "";
        if (!CHECK_EQ_INT(riglog_parse("mem", text, len, &log, err), 0)) {
            fprintf(stderr, "  %g Hz, %d decimals: %s\n", cases[c].hz, cases[c].decimals, err);
        }
        CHECK_NEAR(log.sample_hz, cases[c].hz, cases[c].hz * 1e-6);
        riglog_free(&log);
        free(text);
    }
}

static void test_overlong_line(void)
{
    const size_t big = 70000;
    char *text = malloc(big + 64);
    size_t len = (size_t)sprintf(text, "# rollrig-log 1\nt_s,phi_rad\n0,");
    memset(text + len, '1', big);
    len += big;
    text[len] = '\n';
    riglog log;
    char err[RIGLOG_ERR_LEN];
    CHECK_EQ_INT(riglog_parse("mem", text, len + 1, &log, err), -1);
    CHECK(strcmp(err, "mem:3: line longer than 65536 bytes") == 0);
    free(text);
}

static char tmpdir[64];

static void make_tmpdir(void)
{
    strcpy(tmpdir, "/tmp/test_riglog.XXXXXX");
    if (mkdtemp(tmpdir) == NULL) {
        perror("mkdtemp");
        exit(1);
    }
}

static void test_round_trip_phi(void)
{
    riglog out;
    CHECK_EQ_INT(riglog_alloc(&out, 200), 0);
    out.sample_hz = 4000.0;
    out.u_inf_mps = 91.0;
    for (size_t i = 0; i < out.n; ++i) {
        out.t_s[i] = 2.0 + (double)i / 4000.0;
        out.phi_rad[i] = -1.12 * cos(0.1 * (double)i) + 1e-17 * (double)i;
        out.u_Nm[i] = sin(0.37 * (double)i) / 3.0;
    }
    char path[128], err[RIGLOG_ERR_LEN];
    snprintf(path, sizeof path, "%s/phi.csv", tmpdir);
    CHECK_EQ_INT(riglog_write(path, &out, err), 0);
    riglog in;
    if (!CHECK_EQ_INT(riglog_read(path, &in, err), 0)) {
        fprintf(stderr, "  %s\n", err);
        return;
    }
    CHECK_EQ_INT(in.n, out.n);
    CHECK_NEAR(in.sample_hz, 4000.0, 0.0);
    CHECK_NEAR(in.u_inf_mps, 91.0, 0.0);
    CHECK(isnan(in.sigma0_rad));
    int exact = 1;
    double worst_t = 0.0;
    for (size_t i = 0; i < in.n; ++i) {
        exact &= in.phi_rad[i] == out.phi_rad[i] && in.u_Nm[i] == out.u_Nm[i];
        worst_t = fmax(worst_t, fabs(in.t_s[i] - out.t_s[i]));
    }
    CHECK(exact);
    /* t_s is written to a thousandth of a step */
    CHECK(worst_t <= 0.5e-3 / 4000.0);
    riglog_free(&in);
    riglog_free(&out);
}

static void test_round_trip_counts(void)
{
    riglog out;
    CHECK_EQ_INT(riglog_alloc(&out, 50), 0);
    out.sample_hz = 1000.0;
    out.encoder_cpr = 16384;
    out.sigma0_rad = 0.523;
    for (size_t i = 0; i < out.n; ++i) {
        out.t_s[i] = (double)i / 1000.0;
        out.phi_rad[i] = ((double)i - 25.0) * 0.01;
    }
    char path[128], err[RIGLOG_ERR_LEN];
    snprintf(path, sizeof path, "%s/counts.csv", tmpdir);
    CHECK_EQ_INT(riglog_write(path, &out, err), 0);
    riglog in;
    CHECK_EQ_INT(riglog_read(path, &in, err), 0);
    CHECK_EQ_INT(in.encoder_cpr, 16384);
    CHECK_NEAR(in.sigma0_rad, 0.523, 0.0);
    double worst = 0.0;
    for (size_t i = 0; i < in.n; ++i) {
        worst = fmax(worst, fabs(in.phi_rad[i] - out.phi_rad[i]));
    }
    /* rounded to the nearest count */
    CHECK(worst <= 0.5 * two_pi / 16384.0 + 1e-15);
    CHECK(worst > 0.0);
    riglog_free(&in);
    riglog_free(&out);
}

static void test_write_errors(void)
{
    riglog out;
    char err[RIGLOG_ERR_LEN];
    CHECK_EQ_INT(riglog_alloc(&out, 3), 0);
    out.sample_hz = 10.0;
    for (size_t i = 0; i < out.n; ++i) {
        out.t_s[i] = 0.1 * (double)i;
    }
    CHECK_EQ_INT(riglog_write("/nonexistent-dir/x.csv", &out, err), -1);
    CHECK(strstr(err, "/nonexistent-dir/x.csv: cannot create") == err);
    out.phi_rad[1] = NAN;
    char path[128];
    snprintf(path, sizeof path, "%s/nan.csv", tmpdir);
    CHECK_EQ_INT(riglog_write(path, &out, err), -1);
    CHECK(strstr(err, "sample 1 is not finite") != NULL);
    CHECK(access(path, F_OK) != 0);
    riglog_free(&out);
}

/* The file reader splits its input in 64 KiB chunks: lines straddling the
 * chunk boundaries must read exactly as the in-memory parser reads them,
 * and errors must name the same line. */
static void test_file_reader_matches_parser(void)
{
    const size_t n = 20000;
    char *text = malloc(64 + n * 40);
    size_t len = (size_t)sprintf(text, "# rollrig-log 1\n# sample_hz=1000\nt_s,phi_rad,u_Nm\n");
    for (size_t i = 0; i < n; ++i) {
        len += (size_t)sprintf(text + len, "%.3f,%.9g,%zu\n", (double)i / 1000.0,
                               sin((double)i * 1e-3), i % 7);
    }
    char path[128], err[RIGLOG_ERR_LEN];
    snprintf(path, sizeof path, "%s/big.csv", tmpdir);
    FILE *f = fopen(path, "wb");
    fwrite(text, 1, len, f);
    fclose(f);
    riglog a, b;
    CHECK_EQ_INT(riglog_read(path, &a, err), 0);
    CHECK_EQ_INT(riglog_parse("mem", text, len, &b, err), 0);
    CHECK_EQ_INT(a.n, n);
    CHECK(a.n == b.n && memcmp(a.phi_rad, b.phi_rad, n * sizeof(double)) == 0 &&
          memcmp(a.u_Nm, b.u_Nm, n * sizeof(double)) == 0);
    riglog_free(&a);
    riglog_free(&b);

    /* corrupt the row of sample 15000 (line 15004) and read again */
    char *row = strstr(text, "\n15.000,") + 1;
    row[0] = 'x';
    f = fopen(path, "wb");
    fwrite(text, 1, len, f);
    fclose(f);
    CHECK_EQ_INT(riglog_read(path, &a, err), -1);
    CHECK(strncmp(err, path, strlen(path)) == 0 && strstr(err, ":15004: t_s: 'x5.000'") != NULL);
    free(text);
    unlink(path);

    /* a line longer than the reader's buffer, spanning chunks */
    f = fopen(path, "wb");
    fputs("# rollrig-log 1\nt_s,phi_rad\n0,", f);
    for (int i = 0; i < 200000; ++i) {
        fputc('1', f);
    }
    fclose(f);
    CHECK_EQ_INT(riglog_read(path, &a, err), -1);
    CHECK(strstr(err, ":3: line longer than 65536 bytes") != NULL);
    unlink(path);

    CHECK_EQ_INT(riglog_read("/nonexistent/log.csv", &a, err), -1);
    CHECK(strstr(err, "/nonexistent/log.csv: cannot open") == err);
}

/* Mutated logs (bytes flipped, inserted, deleted, cut short): each parse
 * either succeeds with finite samples on a regular grid or fails with a
 * "mem:" message; ASan checks that no byte outside the input is read. */
static void test_mutations(void)
{
    const char *seed = "# rollrig-log 1\n# sample_hz=1000\n# encoder_cpr=16384\n"
                       "t_s,enc_counts,u_Nm,extra\n0.000,-2920,0,a\n0.001,-2919,0.5,b\n"
                       "0.002,-2918,1e-3,c\n0.003,-2917,-2,d\n";
    const char alphabet[] = "0123456789.,-+eE#=\n\r \t\0xnaif_";
    const size_t seed_len = strlen(seed);
    unsigned state = 12345u;
    int accepted = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        char buf[512];
        size_t len = seed_len;
        memcpy(buf, seed, len);
        const int edits = 1 + trial % 4;
        for (int e = 0; e < edits; ++e) {
            state = state * 1103515245u + 12345u;
            const size_t at = (state >> 8) % (len + 1);
            const char c = alphabet[(state >> 20) % (sizeof alphabet - 1)];
            switch ((state >> 4) % 4) {
            case 0:
                if (at < len) {
                    buf[at] = c;
                }
                break;
            case 1:
                if (len < sizeof buf) {
                    memmove(buf + at + 1, buf + at, len - at);
                    buf[at] = c;
                    ++len;
                }
                break;
            case 2:
                if (at < len) {
                    memmove(buf + at, buf + at + 1, len - at - 1);
                    --len;
                }
                break;
            default:
                len = at;
            }
        }
        char *exact = malloc(len ? len : 1);
        memcpy(exact, buf, len);
        riglog log;
        char err[RIGLOG_ERR_LEN] = "";
        const int rc = riglog_parse("mem", exact, len, &log, err);
        free(exact);
        if (rc == 0) {
            ++accepted;
            int sane = log.n > 0 && log.sample_hz > 0.0;
            for (size_t i = 0; i < log.n; ++i) {
                sane &= isfinite(log.t_s[i]) && isfinite(log.phi_rad[i]) && isfinite(log.u_Nm[i]);
                sane &= i == 0 || log.t_s[i] > log.t_s[i - 1];
            }
            if (!CHECK(sane)) {
                break;
            }
            riglog_free(&log);
        } else if (!CHECK(strncmp(err, "mem", 3) == 0 && strlen(err) > 5)) {
            break;
        }
    }
    /* the mutations must leave some logs valid, or this tests only rejection */
    CHECK(accepted > 100);
}

static void remove_tmpdir(void)
{
    char path[128];
    const char *names[] = {"phi.csv", "counts.csv"};
    for (size_t i = 0; i < 2; ++i) {
        snprintf(path, sizeof path, "%s/%s", tmpdir, names[i]);
        unlink(path);
    }
    rmdir(tmpdir);
}

/* A path of 3000 characters: the message keeps the line and the reason. */
static void test_long_path_keeps_line_and_reason(void)
{
    static char name[3001];
    memset(name, 'r', 3000);
    name[3000] = '\0';
    const char text[] = "# rollrig-log 1\nt_s,phi_rad\n0,0\n0.001,x\n";
    riglog log;
    char err[RIGLOG_ERR_LEN] = "";
    CHECK_EQ_INT(riglog_parse(name, text, sizeof text - 1, &log, err), -1);
    if (!CHECK(strstr(err, "rrr:4: phi_rad") != NULL)) {
        fprintf(stderr, "  %s\n", err);
    }
    CHECK(strstr(err, "...") != NULL && strlen(err) < RIGLOG_ERR_LEN);
}

int main(void)
{
    make_tmpdir();
    RUN_TEST(test_encoder_log);
    RUN_TEST(test_phi_log_without_torque);
    RUN_TEST(test_tolerated_forms);
    RUN_TEST(test_structure_errors);
    RUN_TEST(test_nul_byte);
    RUN_TEST(test_metadata_errors);
    RUN_TEST(test_field_errors);
    RUN_TEST(test_time_errors);
    RUN_TEST(test_time_drift);
    RUN_TEST(test_time_rounding_accepted);
    RUN_TEST(test_overlong_line);
    RUN_TEST(test_round_trip_phi);
    RUN_TEST(test_round_trip_counts);
    RUN_TEST(test_write_errors);
    RUN_TEST(test_file_reader_matches_parser);
    RUN_TEST(test_mutations);
    remove_tmpdir();
    RUN_TEST(test_long_path_keeps_line_and_reason);
    return harness_finish("test_riglog");
}
