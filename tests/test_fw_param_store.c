/*
 * The parameter store (firmware/param_store.h) on the host NOR fake
 * (hal/host/flash_fake.h): a save cut by a power loss after every single
 * byte operation still boots on a valid set, the old one or the new one
 * bit for bit; the sequence number wraps; both sectors bad, one erased;
 * and the app's side: boot load, `save`, its refusal with the servo on,
 * status, and the tick coming back in step after the erase froze it.
 *
 * The expected sets are made here from presets and compared as encoded
 * blocks; the records for the wrap-around test are written here from the
 * layout param_store.h documents.
 */
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "crc32.h"
#include "fw_plant.h"
#include "hal_errors.h"
#include "harness.h"
#include "host/flash_fake.h"
#include "host/hal_fake.h"
#include "param_block.h"
#include "param_store.h"

#define DT_S 0.001
/* A record as param_store.h lays it out: magic, sequence, the block
 * padded to a word, CRC. */
#define RECORD_BYTES (8u + (PARAM_BLOCK_SIZE + 3u) / 4u * 4u + 4u)

/* Three distinct valid sets. */
static model_params set_of(const char *preset, float e0_scale)
{
    model_params p;
    model_preset(preset, &p);
    p.e[0] *= e0_scale;
    return p;
}

static bool same_set(const model_params *x, const model_params *y)
{
    uint8_t bx[PARAM_BLOCK_SIZE], by[PARAM_BLOCK_SIZE];
    param_block_encode(x, bx);
    param_block_encode(y, by);
    return memcmp(bx, by, sizeof bx) == 0;
}

/* What boot loads: the stored set, or the preset when none is valid. */
static model_params boot_set(param_store *s)
{
    model_params p;
    model_preset(APP_DEFAULT_PRESET, &p);
    (void)param_store_load(s, DT_S, &p);
    return p;
}

typedef struct {
    uint8_t bytes[HAL_FLASH_SECTORS][HAL_FLASH_SECTOR_BYTES];
} flash_image;

static void snapshot(flash_image *f)
{
    for (uint32_t k = 0; k < HAL_FLASH_SECTORS; ++k) {
        for (uint32_t i = 0; i < HAL_FLASH_SECTOR_BYTES; ++i) {
            f->bytes[k][i] = flash_fake_peek(k, i);
        }
    }
}

static void restore(const flash_image *f)
{
    flash_fake_reset();
    for (uint32_t k = 0; k < HAL_FLASH_SECTORS; ++k) {
        for (uint32_t i = 0; i < HAL_FLASH_SECTOR_BYTES; ++i) {
            flash_fake_poke(k, i, f->bytes[k][i]);
        }
    }
}

static flash_image before;

/*
 * From the flash as `prior` saves left it, save `next` with the power cut
 * after every operation count the save takes; boot after each cut. The
 * board must come up on the old set (the newest before the save, or the
 * preset) or the new one, never anything else; the new one only once the
 * save has written its last byte; and a save after the cut must work.
 */
static void cut_every_byte(const model_params *prior, size_t n_prior, const model_params *next)
{
    flash_fake_reset();
    param_store s;
    model_params old = boot_set(&s);
    for (size_t i = 0; i < n_prior; ++i) {
        CHECK_EQ_INT(param_store_save(&s, &prior[i], DT_S), PARAM_STORE_OK);
        old = prior[i];
    }
    snapshot(&before);
    const uint64_t ops_before = flash_fake_ops();
    CHECK_EQ_INT(param_store_save(&s, next, DT_S), PARAM_STORE_OK);
    const uint64_t cost = flash_fake_ops() - ops_before;
    /* An erase, then the record's bytes. */
    CHECK_EQ_INT(cost, 1u + RECORD_BYTES);

    int wrong = 0;
    int new_before_end = 0;
    for (uint64_t cut = 0; cut < cost; ++cut) {
        restore(&before);
        param_store t;
        (void)boot_set(&t);
        flash_fake_cut_after(cut);
        CHECK_EQ_INT(param_store_save(&t, next, DT_S), HAL_FLASH_EPOWER);
        flash_fake_power_on();
        param_store u;
        const model_params booted = boot_set(&u);
        if (same_set(&booted, next)) {
            new_before_end++;
        } else if (!same_set(&booted, &old)) {
            wrong++;
        }
        /* The cut left the old record in force: the next save goes where
         * the cut one went, and then boots on the new set. */
        if (cut % 37u == 0u) {
            CHECK_EQ_INT(param_store_save(&u, next, DT_S), PARAM_STORE_OK);
            param_store v;
            const model_params again = boot_set(&v);
            CHECK(same_set(&again, next));
        }
    }
    CHECK_EQ_INT(wrong, 0);
    CHECK_EQ_INT(new_before_end, 0);
}

static void test_torn_first_save_keeps_the_preset(void)
{
    const model_params next = set_of("poly5_ic2", 1.0f);
    cut_every_byte(NULL, 0u, &next);
}

static void test_torn_save_keeps_the_old_set(void)
{
    const model_params prior[1] = {set_of("poly5_ic2", 1.0f)};
    const model_params next = set_of("poly5_ic1", 1.25f);
    cut_every_byte(prior, 1u, &next);
}

/* The third save erases a sector that holds a valid, older record. */
static void test_torn_save_over_an_older_record(void)
{
    const model_params prior[2] = {set_of("poly5_ic2", 1.0f), set_of("poly5_ic1", 1.25f)};
    const model_params next = set_of("poly5_ic2", 0.75f);
    cut_every_byte(prior, 2u, &next);
}

/* A record written as param_store.h lays it out, into sector k. */
static void write_record(uint32_t k, uint32_t seq, const model_params *p)
{
    uint8_t r[RECORD_BYTES];
    memset(r, 0xFF, sizeof r);
    const uint32_t head[2] = {PARAM_STORE_MAGIC, seq};
    for (size_t i = 0; i < 8u; ++i) {
        r[i] = (uint8_t)(head[i / 4u] >> (8u * (i % 4u)));
    }
    param_block_encode(p, r + 8);
    const size_t crc_at = sizeof r - 4u;
    const uint32_t crc = crc32_I(r, crc_at);
    for (size_t i = 0; i < 4u; ++i) {
        r[crc_at + i] = (uint8_t)(crc >> (8u * i));
    }
    CHECK_EQ_INT(hal_flash_erase(k), HAL_OK);
    CHECK_EQ_INT(hal_flash_program(k, 0u, r, sizeof r), HAL_OK);
}

static uint32_t stored_seq(uint32_t k)
{
    uint32_t v = 0;
    for (uint32_t i = 0; i < 4u; ++i) {
        v |= (uint32_t)flash_fake_peek(k, 4u + i) << (8u * i);
    }
    return v;
}

static void test_sequence_wraps(void)
{
    const model_params x = set_of("poly5_ic1", 1.0f);
    const model_params y = set_of("poly5_ic2", 1.0f);
    const model_params z = set_of("poly5_ic1", 1.5f);
    const model_params w = set_of("poly5_ic2", 0.5f);
    flash_fake_reset();
    write_record(0u, 0xFFFFFFFEu, &x);
    write_record(1u, 0xFFFFFFFFu, &y);
    param_store s;
    model_params p = boot_set(&s);
    CHECK(same_set(&p, &y));
    CHECK_EQ_INT(s.newest, 1);

    CHECK_EQ_INT(param_store_save(&s, &z, DT_S), PARAM_STORE_OK);
    CHECK_EQ_INT(stored_seq(0u), 0);
    p = boot_set(&s);
    CHECK(same_set(&p, &z)); /* 0 is newer than 0xFFFFFFFF */

    CHECK_EQ_INT(param_store_save(&s, &w, DT_S), PARAM_STORE_OK);
    CHECK_EQ_INT(stored_seq(1u), 1);
    p = boot_set(&s);
    CHECK(same_set(&p, &w));
    CHECK_EQ_INT(s.newest, 1);
    CHECK_EQ_INT(s.seq[0], 0);
    CHECK_EQ_INT(s.seq[1], 1);
}

static void test_both_sectors_bad(void)
{
    const model_params x = set_of("poly5_ic2", 1.0f);
    const model_params preset = set_of(APP_DEFAULT_PRESET, 1.0f);
    flash_fake_reset();
    write_record(0u, 1u, &x);
    write_record(1u, 2u, &x);
    flash_fake_poke(0u, 40u, (uint8_t)(flash_fake_peek(0u, 40u) ^ 0x04u)); /* bit rot */
    flash_fake_poke(1u, 0u, 0x00u);                                       /* not a record */
    param_store s;
    model_params p = preset;
    CHECK_EQ_INT(param_store_load(&s, DT_S, &p), PARAM_STORE_EERASED);
    CHECK(same_set(&p, &preset));
    CHECK_EQ_INT(s.state[0], PARAM_STORE_ECRC);
    CHECK_EQ_INT(s.state[1], PARAM_STORE_EMAGIC);
    CHECK_EQ_INT(s.newest, PARAM_STORE_NONE);

    /* Intact records whose set the model refuses at this control step
     * (T shorter than a tick). */
    model_params bad = x;
    bad.T_s = 0.0004;
    write_record(0u, 3u, &bad);
    CHECK_EQ_INT(param_store_load(&s, DT_S, &p), PARAM_STORE_EERASED);
    CHECK_EQ_INT(s.state[0], PARAM_STORE_EBLOCK);

    /* A save over two bad sectors goes to A and is then what boots. */
    CHECK_EQ_INT(param_store_save(&s, &x, DT_S), PARAM_STORE_OK);
    CHECK_EQ_INT(s.written, 0);
    p = boot_set(&s);
    CHECK(same_set(&p, &x));
    CHECK_EQ_INT(stored_seq(0u), 1);
}

static void test_one_sector_erased(void)
{
    const model_params x = set_of("poly5_ic2", 1.0f);
    const model_params y = set_of("poly5_ic1", 1.5f);
    for (uint32_t k = 0; k < HAL_FLASH_SECTORS; ++k) {
        flash_fake_reset();
        write_record(k, 7u, &x);
        param_store s;
        model_params p = boot_set(&s);
        CHECK(same_set(&p, &x));
        CHECK_EQ_INT(s.newest, k);
        CHECK_EQ_INT(s.state[1u - k], PARAM_STORE_EERASED);
        CHECK_EQ_INT(param_store_save(&s, &y, DT_S), PARAM_STORE_OK);
        CHECK_EQ_INT(s.written, 1u - k);
        CHECK_EQ_INT(stored_seq(1u - k), 8);
        p = boot_set(&s);
        CHECK(same_set(&p, &y));
        /* The older record is still there, untouched. */
        CHECK_EQ_INT(s.state[k], PARAM_STORE_OK);
        CHECK_EQ_INT(s.seq[k], 7);
    }
}

/* The fake behaves as NOR flash does (RM0090 3.5.4). */
static void test_fake_is_nor(void)
{
    flash_fake_reset();
    CHECK_EQ_INT(flash_fake_peek(1u, 100u), 0xFF);
    const uint8_t first[4] = {0x0F, 0xF0, 0x00, 0xFF};
    CHECK_EQ_INT(hal_flash_program(1u, 100u, first, 4u), HAL_OK);
    /* A 1 over a 0 has no effect: the AND stays, and the check says so. */
    const uint8_t second[4] = {0xFF, 0x3C, 0x55, 0x81};
    CHECK_EQ_INT(hal_flash_program(1u, 100u, second, 4u), HAL_FLASH_EVERIFY);
    uint8_t got[4];
    CHECK_EQ_INT(hal_flash_read(1u, 100u, got, 4u), HAL_OK);
    CHECK_EQ_INT(got[0], 0x0F);
    CHECK_EQ_INT(got[1], 0x30);
    CHECK_EQ_INT(got[2], 0x00);
    CHECK_EQ_INT(got[3], 0x81);
    CHECK_EQ_INT(hal_flash_erase(1u), HAL_OK);
    CHECK_EQ_INT(flash_fake_peek(1u, 101u), 0xFF);
    CHECK_EQ_INT(hal_flash_program(1u, 102u, first, 4u), HAL_EINVAL);
    CHECK_EQ_INT(hal_flash_program(1u, 100u, first, 3u), HAL_EINVAL);
    CHECK_EQ_INT(hal_flash_program(1u, HAL_FLASH_SECTOR_BYTES - 4u, first, 8u), HAL_EINVAL);
    CHECK_EQ_INT(hal_flash_erase(HAL_FLASH_SECTORS), HAL_EINVAL);

    /* A cut after 5 bytes: exactly 5 written, then nothing reaches it. */
    const uint8_t zeros[8] = {0};
    flash_fake_cut_after(5u);
    CHECK_EQ_INT(hal_flash_program(0u, 0u, zeros, 8u), HAL_FLASH_EPOWER);
    CHECK_EQ_INT(hal_flash_erase(0u), HAL_FLASH_EPOWER);
    flash_fake_power_on();
    CHECK_EQ_INT(flash_fake_peek(0u, 4u), 0x00);
    CHECK_EQ_INT(flash_fake_peek(0u, 5u), 0xFF);
    /* A cut in an erase leaves half the sector as it was. */
    flash_fake_cut_after(0u);
    CHECK_EQ_INT(hal_flash_erase(0u), HAL_FLASH_EPOWER);
    flash_fake_power_on();
    CHECK_EQ_INT(flash_fake_peek(0u, 4u), 0xFF);
    flash_fake_poke(0u, HAL_FLASH_SECTOR_BYTES - 1u, 0x12u);
    flash_fake_cut_after(0u);
    CHECK_EQ_INT(hal_flash_erase(0u), HAL_FLASH_EPOWER);
    flash_fake_power_on();
    CHECK_EQ_INT(flash_fake_peek(0u, HAL_FLASH_SECTOR_BYTES - 1u), 0x12);
}

/* ---- the app: boot, save, status ------------------------------------ */

static app a;

static void boot(int32_t position)
{
    hal_fake_reset();
    const app_config cfg = app_config_default();
    app_init(&a, &cfg);
    hal_fake_encoder_set_position(position);
    fw_ticks(&a, 3);
}

static void test_app_boots_on_the_saved_set(void)
{
    flash_fake_reset();
    boot(-2920);
    fw_send(&a, "status\n");
    CHECK(fw_reply_has(" params=preset store=erased,erased"));

    /* A committed set, saved, is what the next boot runs. */
    fw_send(&a, "preset poly5_ic2\n");
    fw_send(&a, "commit\n");
    fw_send(&a, "save\n");
    CHECK(fw_reply_is("ok save A:1"));
    fw_send(&a, "save\n");
    CHECK(fw_reply_is("ok save B:2"));
    boot(-2920);
    CHECK(a.params[a.active_slot].T_s == 0.12);
    CHECK_EQ_INT(a.faults, 0);
    fw_send(&a, "status\n");
    CHECK(fw_reply_has(" params=B:2 store=1,2"));

    /* Sector B damaged: boot falls back to A's record, and says so. */
    flash_fake_poke(1u, 60u, (uint8_t)(flash_fake_peek(1u, 60u) ^ 0x80u));
    boot(-2920);
    CHECK(a.params[a.active_slot].T_s == 0.12);
    fw_send(&a, "status\n");
    CHECK(fw_reply_has(" params=A:1 store=1,crc"));
    flash_fake_reset();
}

static void test_save_refused_with_the_servo_on(void)
{
    flash_fake_reset();
    boot(0);
    fw_send(&a, "mode hold 0\n");
    fw_send(&a, "start\n");
    CHECK(fw_reply_is("ok start"));
    const uint64_t ops = flash_fake_ops();
    fw_send(&a, "save\n");
    CHECK(fw_reply_is("err -7 busy: save: servo running, stop first | save"));
    CHECK_EQ_INT(flash_fake_ops(), ops); /* the flash untouched */
    CHECK(hal_fake_servo_enabled());
    fw_send(&a, "stop\n");
    fw_send(&a, "save A\n");
    CHECK(fw_reply_starts("err -2 args"));
    fw_send(&a, "save\n");
    CHECK(fw_reply_is("ok save A:1"));
    flash_fake_reset();
}

/* A failing flash gives an error reply naming the step, the sector and
 * the cause; the set in force and the other sector stay as they were. */
static void test_save_failure_reply(void)
{
    flash_fake_reset();
    boot(0);
    fw_send(&a, "save\n");
    CHECK(fw_reply_is("ok save A:1"));
    flash_fake_cut_after(40u);
    fw_send(&a, "save\n");
    CHECK(fw_reply_is("err -12 flash: save: program B: power -20 | save"));
    flash_fake_power_on();
    boot(0);
    fw_send(&a, "status\n");
    CHECK(fw_reply_has(" params=A:1 store=1,crc"));
    flash_fake_reset();
}

/* The erase freezes the board while the wing rolls on (0.77 rad in the
 * half second, eight times what a tick may believe): the tick must come
 * back in step, neither rejecting the new angle as a jump run nor
 * latching the encoder fault. */
static void wing_rolls_on(void)
{
    hal_fake_encoder_set_position(2000);
}

static void test_tick_resyncs_after_the_erase(void)
{
    flash_fake_reset();
    boot(0);
    flash_fake_on_erase(wing_rolls_on);
    fw_send(&a, "save\n");
    CHECK(fw_reply_is("ok save A:1"));
    fw_ticks(&a, 20);
    CHECK_EQ_INT(a.faults, 0);
    CHECK_EQ_INT(a.enc.position, 2000);
    CHECK_EQ_INT(a.counters.enc_jumps, 0);
    flash_fake_reset();
}

int main(void)
{
    RUN_TEST(test_fake_is_nor);
    RUN_TEST(test_torn_first_save_keeps_the_preset);
    RUN_TEST(test_torn_save_keeps_the_old_set);
    RUN_TEST(test_torn_save_over_an_older_record);
    RUN_TEST(test_sequence_wraps);
    RUN_TEST(test_both_sectors_bad);
    RUN_TEST(test_one_sector_erased);
    RUN_TEST(test_app_boots_on_the_saved_set);
    RUN_TEST(test_save_refused_with_the_servo_on);
    RUN_TEST(test_save_failure_reply);
    RUN_TEST(test_tick_resyncs_after_the_erase);
    return harness_finish("test_fw_param_store");
}
