/* The console's reader of the board's replies (host-sim/console_reply.h),
 * on replies written as firmware/reply.c writes them. */
#include <stdio.h>
#include <string.h>

#include "console_reply.h"
#include "harness.h"

static int parse(const char *text, console_reply *r)
{
    return console_reply_parse(text, strlen(text), r);
}

static void test_ok_replies(void)
{
    console_reply r;
    CHECK_EQ_INT(parse("ok commit", &r), 0);
    CHECK(r.ok && strcmp(r.name, "commit") == 0 && !r.has_param);
    CHECK_EQ_INT(parse("ok status mode=off phi=-1.12e+00", &r), 0);
    CHECK(r.ok && strcmp(r.name, "status") == 0);
    CHECK_EQ_INT(parse("ok param effect.coulomb_Nm 0x3c4ccccd", &r), 0);
    CHECK(r.has_param && strcmp(r.key, "effect.coulomb_Nm") == 0);
    CHECK_EQ_INT(r.bits, 0x3c4ccccdu);
}

static void test_err_replies(void)
{
    console_reply r;
    CHECK_EQ_INT(parse("err -9 key: param: no such key | param flux 1", &r), 0);
    CHECK(!r.ok && r.code == -9 && strcmp(r.name, "key") == 0);
    CHECK(r.refused != NULL && r.refused_len == 12u && memcmp(r.refused, "param flux 1", 12u) == 0);
    CHECK_EQ_INT(parse("err -8 params: commit: model_params_validate -4", &r), 0);
    CHECK(r.code == -8 && strcmp(r.name, "params") == 0 && r.refused == NULL);
}

/* Not the reply's form: refused, whatever a cut frame or noise leaves. */
static void test_malformed(void)
{
    console_reply r;
    const char *bad[] = {
        "", "ok", "ok ", "okcommit", "err", "err -x key: a", "err 9 key: a", "err -0 ok: a",
        "err -9 key a", "ok param e1", "ok param e1 0x3c4ccccd ", "ok param e1 0x3C4CCCCD",
        "ok param e1 3c4ccccd", "ok param  0x3c4ccccd", "hello", "ok param e\tx 0x3c4ccccd",
    };
    for (size_t i = 0u; i < sizeof bad / sizeof bad[0]; ++i) {
        if (!CHECK(parse(bad[i], &r) != 0)) {
            fprintf(stderr, "  accepted '%s'\n", bad[i]);
        }
    }
    /* A read-back cut short by the length given, not by a terminator. */
    CHECK(console_reply_parse("ok param e1 0x3c4ccccd", 20u, &r) != 0);
}

int main(void)
{
    RUN_TEST(test_ok_replies);
    RUN_TEST(test_err_replies);
    RUN_TEST(test_malformed);
    return harness_finish("test_console_reply");
}
