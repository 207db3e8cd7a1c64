/*
 * Stored parameter blocks (firmware/param_block.c): every preset survives
 * the round trip bit for bit; every single-bit flip, every truncation,
 * erased flash, another version, a wrong size, a meaningless field and a
 * set the model refuses are each refused with their own code, and the
 * caller's set is left as it was.
 */
#include <string.h>

#include "crc32.h"
#include "effect_table.h"
#include "harness.h"
#include "model.h"
#include "param_block.h"

#define DT_S 1e-3

/* A set with every field in use: the preset, an envelope, effects. */
static void full_set(model_params *p)
{
    model_preset("poly5_ic2", p);
    p->has_envelope = true;
    p->envelope_r = (model_range){REAL_C(-0.4), REAL_C(6.5)};
    p->envelope_l = (model_range){REAL_C(-0.3), REAL_C(6.25)};
    /* each row its own value; rising, so that a row bounded below by an
     * earlier one (breakaway_Nm by coulomb_Nm) passes */
    for (size_t i = 0u; i < MODEL_EFFECT_COUNT; ++i) {
        *model_effect_field(&p->effects, i) = REAL_C(0.001) * (real_t)(i + 1u);
    }
}

/* A recognisable set that no decode may overwrite on failure. */
static void sentinel(model_params *p)
{
    memset(p, 0, sizeof *p);
    p->order = 99u;
    p->T_s = -7.0;
}

static bool is_sentinel(const model_params *p)
{
    return p->order == 99u && p->T_s == -7.0;
}

static void test_round_trip_every_preset(void)
{
    for (uint32_t i = 0; model_preset_name(i) != NULL; ++i) {
        model_params p, q;
        model_preset(model_preset_name(i), &p);
        uint8_t block[PARAM_BLOCK_SIZE], again[PARAM_BLOCK_SIZE];
        CHECK_EQ_INT(param_block_encode(&p, block), PARAM_BLOCK_SIZE);
        CHECK_EQ_INT(param_block_decode(block, sizeof block, DT_S, &q, NULL), PARAM_BLOCK_OK);
        CHECK(q.T_s == p.T_s && q.order == p.order && q.form == p.form);
        for (uint32_t k = 0; k < MODEL_MAX_COEFFS; ++k) {
            CHECK(memcmp(&q.e[k], &p.e[k], sizeof q.e[k]) == 0);
        }
        CHECK(q.rig.l_ref_s == p.rig.l_ref_s && q.rig.I_w_kgm2 == p.rig.I_w_kgm2);
        param_block_encode(&q, again);
        CHECK(memcmp(block, again, sizeof block) == 0);
    }
    model_params p, q;
    full_set(&p);
    uint8_t block[PARAM_BLOCK_SIZE], again[PARAM_BLOCK_SIZE];
    param_block_encode(&p, block);
    CHECK_EQ_INT(param_block_decode(block, sizeof block, DT_S, &q, NULL), PARAM_BLOCK_OK);
    CHECK(q.has_envelope && q.envelope_l.max == p.envelope_l.max);
    CHECK(memcmp(&q.effects, &p.effects, sizeof q.effects) == 0);
    param_block_encode(&q, again);
    CHECK(memcmp(block, again, sizeof block) == 0);
}

/* One bit flipped anywhere: refused, and the caller's set untouched. */
static void test_every_bit_flip_refused(void)
{
    model_params p;
    full_set(&p);
    uint8_t block[PARAM_BLOCK_SIZE];
    param_block_encode(&p, block);
    int accepted = 0, crc = 0;
    for (size_t bit = 0; bit < 8u * sizeof block; ++bit) {
        uint8_t bad[PARAM_BLOCK_SIZE];
        memcpy(bad, block, sizeof bad);
        bad[bit / 8u] ^= (uint8_t)(1u << (bit % 8u));
        model_params q;
        sentinel(&q);
        const int rc = param_block_decode(bad, sizeof bad, DT_S, &q, NULL);
        accepted += rc == PARAM_BLOCK_OK;
        crc += rc == PARAM_BLOCK_ECRC;
        if (rc != PARAM_BLOCK_OK) {
            CHECK(is_sentinel(&q));
        }
        if (bit >= 32u && bit < 48u) {
            CHECK_EQ_INT(rc, PARAM_BLOCK_ECRC); /* the version is under the CRC */
        }
        if (bit < 32u) {
            CHECK_EQ_INT(rc, PARAM_BLOCK_EMAGIC);
        }
    }
    CHECK_EQ_INT(accepted, 0);
    /* All but the magic and the length word end at the CRC. */
    CHECK(crc >= (int)(8u * (sizeof block - 8u)));
}

/* Half-written: every shorter prefix is refused. */
static void test_truncated_refused(void)
{
    model_params p;
    full_set(&p);
    uint8_t block[PARAM_BLOCK_SIZE];
    param_block_encode(&p, block);
    for (size_t len = 0; len < sizeof block; ++len) {
        model_params q;
        sentinel(&q);
        const int rc = param_block_decode(block, len, DT_S, &q, NULL);
        CHECK(rc == (len < 12u ? PARAM_BLOCK_ESHORT : PARAM_BLOCK_ELENGTH));
        CHECK(is_sentinel(&q));
    }
}

static void test_erased_and_zeroed_flash(void)
{
    uint8_t flash[PARAM_BLOCK_SIZE];
    model_params q;
    sentinel(&q);
    memset(flash, 0xFF, sizeof flash);
    CHECK_EQ_INT(param_block_decode(flash, sizeof flash, DT_S, &q, NULL), PARAM_BLOCK_EMAGIC);
    memset(flash, 0x00, sizeof flash);
    CHECK_EQ_INT(param_block_decode(flash, sizeof flash, DT_S, &q, NULL), PARAM_BLOCK_EMAGIC);
    CHECK(is_sentinel(&q));
    CHECK(strcmp(param_block_error_name(PARAM_BLOCK_EMAGIC), "magic") == 0);
    CHECK(strcmp(param_block_error_name(-42), "?") == 0);
}

/* Little-endian helpers for forging blocks with a correct CRC. */
static void put_le(uint8_t *p, uint32_t v, unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        p[i] = (uint8_t)(v >> (8u * i));
    }
}

static void reseal(uint8_t *block, size_t payload)
{
    put_le(block + 8u + payload, crc32_I(block, 8u + payload), 4u);
}

/* Intact blocks that are still wrong: another version, a payload of the
 * wrong size, a form byte with no meaning, a set the model refuses. */
static void test_intact_but_wrong(void)
{
    model_params p, q;
    full_set(&p);
    uint8_t block[PARAM_BLOCK_SIZE + 16u];
    param_block_encode(&p, block);

    put_le(block + 4u, PARAM_BLOCK_VERSION + 1u, 2u);
    reseal(block, PARAM_BLOCK_PAYLOAD);
    sentinel(&q);
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE, DT_S, &q, NULL), PARAM_BLOCK_EVERSION);
    CHECK(is_sentinel(&q));

    /* A block of layout 1, before breakaway_Nm was appended: its payload
     * one float shorter. */
    param_block_encode(&p, block);
    put_le(block + 4u, 1u, 2u);
    put_le(block + 6u, PARAM_BLOCK_PAYLOAD - 4u, 2u);
    reseal(block, PARAM_BLOCK_PAYLOAD - 4u);
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE - 4u, DT_S, &q, NULL),
                 PARAM_BLOCK_EVERSION);
    CHECK(is_sentinel(&q));

    param_block_encode(&p, block);
    put_le(block + 6u, PARAM_BLOCK_PAYLOAD + 4u, 2u);
    memset(block + 8u + PARAM_BLOCK_PAYLOAD, 0, 4u);
    reseal(block, PARAM_BLOCK_PAYLOAD + 4u);
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE + 4u, DT_S, &q, NULL), PARAM_BLOCK_ESIZE);

    param_block_encode(&p, block);
    block[8] = 7u; /* form */
    reseal(block, PARAM_BLOCK_PAYLOAD);
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE, DT_S, &q, NULL), PARAM_BLOCK_EFIELD);
    param_block_encode(&p, block);
    block[11] = 1u; /* padding */
    reseal(block, PARAM_BLOCK_PAYLOAD);
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE, DT_S, &q, NULL), PARAM_BLOCK_EFIELD);
    CHECK(is_sentinel(&q));

    model_params bad = p;
    bad.T_s = 0.3; /* beyond MODEL_T_MAX_S */
    param_block_encode(&bad, block);
    int model_error = 0;
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE, DT_S, &q, &model_error),
                 PARAM_BLOCK_EINVALID);
    CHECK_EQ_INT(model_error, MODEL_ET_RANGE);
    bad = p;
    bad.rig.I_w_kgm2 = REAL_C(-1.0);
    param_block_encode(&bad, block);
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE, DT_S, &q, &model_error),
                 PARAM_BLOCK_EINVALID);
    CHECK_EQ_INT(model_error, MODEL_ERIG);
    CHECK(is_sentinel(&q));
    /* The step matters: T = 0.12 s is less than two 70 ms steps. */
    param_block_encode(&p, block);
    CHECK_EQ_INT(param_block_decode(block, PARAM_BLOCK_SIZE, 0.07, &q, &model_error),
                 PARAM_BLOCK_EINVALID);
    CHECK_EQ_INT(model_error, MODEL_EDELAY_CAPACITY);
}

int main(void)
{
    RUN_TEST(test_round_trip_every_preset);
    RUN_TEST(test_every_bit_flip_refused);
    RUN_TEST(test_truncated_refused);
    RUN_TEST(test_erased_and_zeroed_flash);
    RUN_TEST(test_intact_but_wrong);
    return harness_finish("test_faults_fw_params");
}
