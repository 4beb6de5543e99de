/* The calibration image in flash, on the target: rattle_calib_verify() accepts the image the
 * build placed in the CALIB region, and rejects a copy with a flipped bit in any CRC-covered
 * byte, a wrong magic or version; the ECU application refuses to start on a rejected
 * image. CRC-32 against its published check value. */
#include <stdint.h>
#include <string.h>

#include "ecu_app.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/impact.h"
#include "rattle/calib.h"
#include "replay_table.h"
#include "target_test.h"

int main(void);

extern const uint8_t __rattle_calib_start__[];

static rattle_calib_t copy; /* RAM copy to corrupt */
static rattle_node_t ecu;

static rattle_err_t no_send(void *ctx, const rattle_can_frame_t *frame, uint32_t t_us)
{
    (void)t_us;
    (void)ctx;
    (void)frame;
    return RATTLE_OK;
}

static void test_crc32_check_value(void)
{
    static const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    TT_EQ_U(rattle_crc32(0u, check, sizeof check), 0xCBF43926u);
    /* chaining: crc(a || b) = crc(crc(a), b) */
    TT_EQ_U(rattle_crc32(rattle_crc32(0u, check, 4u), check + 4, 5u), 0xCBF43926u);
}

static void test_image_in_flash_verifies(void)
{
    rattle_diag_t d;
    TT_CHECK((const void *)&replay_calib == (const void *)__rattle_calib_start__);
    TT_EQ((uintptr_t)&replay_calib, 0x003F0000u); /* the CALIB region of the linker script */
    TT_EQ(rattle_calib_verify(&replay_calib, &d), RATTLE_OK);
    TT_EQ(rattle_ecu_init(&ecu, &replay_calib, no_send, NULL, &d), RATTLE_OK);
}

/* The CRC-covered fields (rattle/calib.h: every field in declaration order, reserved fields
 * excluded), as byte ranges of the struct: padding and reserved bytes are not data. */
typedef struct span {
    size_t off;
    size_t len;
} span_t;

#define F(type, base, field)                                                                       \
    {                                                                                              \
        (base) + offsetof(type, field), sizeof(((type *)0)->field)                                 \
    }
#define CAL(field) F(rattle_calib_t, 0u, field)
#define EST(field) F(rattle_est_config_t, offsetof(rattle_calib_t, est), field)
#define OIL(field) F(rattle_oil_params_t, offsetof(rattle_calib_t, oil), field)
#define P0         offsetof(rattle_calib_t, pair)
#define CO(field)  F(rattle_gear_coef_t, P0, field)
#define DR(field)  F(rattle_drag_params_t, P0 + offsetof(rattle_gear_coef_t, drag), field)

static const span_t covered[] = {CAL(magic),
                                 CAL(version),
                                 CAL(n_pairs),
                                 EST(sample_rate_hz),
                                 EST(cylinders),
                                 EST(strokes),
                                 EST(speed_min),
                                 EST(speed_max),
                                 EST(step_max),
                                 EST(avg_periods),
                                 EST(settle_periods),
                                 OIL(nu40),
                                 OIL(nu100),
                                 CO(rb_pinion),
                                 CO(rb_wheel),
                                 CO(half_backlash),
                                 CO(pinion_ratio),
                                 CO(rms_ref),
                                 CO(impact_model),
                                 CO(rms_model),
                                 DR(mode),
                                 DR(t_const),
                                 DR(f0),
                                 DR(dm),
                                 DR(t1),
                                 DR(density),
                                 DR(area),
                                 DR(depth),
                                 DR(diameter),
                                 DR(volume),
                                 DR(radius),
                                 CO(omega_n),
                                 CO(omega_d),
                                 CO(c_g),
                                 CO(g_approx),
                                 CO(g_exact),
                                 CO(c19),
                                 CO(aw_per_torque),
                                 CO(crit_per_torque),
                                 CO(rb_pinion_m),
                                 CO(backlash_q64),
                                 CO(wheel_per_pinion),
                                 CO(log2_omega_n_g),
                                 CO(log2_rms_ref),
                                 CO(log2_4b),
                                 CO(log2_omega_n),
                                 CAL(crc)};

static void test_corruption_rejected(void)
{
    rattle_diag_t d;
    uint32_t accepted = 0u;
    uint32_t tried = 0u;
    for (size_t k = 0; k < sizeof covered / sizeof covered[0]; k++) {
        for (size_t i = covered[k].off; i < covered[k].off + covered[k].len; i++) {
            for (unsigned bit = 0; bit < 8u; bit += 7u) { /* lowest and highest bit */
                memcpy(&copy, &replay_calib, sizeof copy);
                ((uint8_t *)&copy)[i] ^= (uint8_t)(1u << bit);
                tried++;
                accepted += (rattle_calib_verify(&copy, &d) == RATTLE_OK) ? 1u : 0u;
            }
        }
    }
    tt_note("single-bit corruptions of covered bytes tried", (int64_t)tried);
    TT_EQ(accepted, 0);
    memcpy(&copy, &replay_calib, sizeof copy);
    copy.crc ^= 0x80000000u;
    TT_EQ(rattle_calib_verify(&copy, &d), RATTLE_ERR_CRC);
    TT_EQ(rattle_ecu_init(&ecu, &copy, no_send, NULL, &d), RATTLE_ERR_CRC);
    memcpy(&copy, &replay_calib, sizeof copy);
    copy.magic = 0u;
    TT_EQ(rattle_calib_verify(&copy, &d), RATTLE_ERR_VERSION);
    memcpy(&copy, &replay_calib, sizeof copy);
    copy.version = (uint16_t)(RATTLE_CALIB_VERSION + 1u);
    TT_EQ(rattle_calib_verify(&copy, &d), RATTLE_ERR_VERSION);
    memcpy(&copy, &replay_calib, sizeof copy);
    copy.reserved ^= 0xFFu; /* documented as not covered: still accepted */
    TT_EQ(rattle_calib_verify(&copy, &d), RATTLE_OK);
}

/* The ECU's lib is built without the kinematic model (RATTLE_NO_KINEMATIC): a calibration that
 * selects it is refused with RATTLE_ERR_NOT_BUILT, naming the field and the pair, and the
 * application does not start; the evaluation itself refuses it too. The shipped models run. */
static void test_kinematic_not_built(void)
{
    rattle_diag_t d;
    memcpy(&copy, &replay_calib, sizeof copy);
    copy.pair[0].impact_model = (uint8_t)RATTLE_IMPACT_KINEMATIC;
    TT_EQ(rattle_calib_seal(&copy), RATTLE_OK);
    TT_EQ(rattle_calib_verify(&copy, &d), RATTLE_ERR_NOT_BUILT);
    TT_EQ(d.field, RATTLE_FIELD_IMPACT_MODEL);
    TT_EQ(d.index, 0);
    TT_EQ(rattle_ecu_init(&ecu, &copy, no_send, NULL, &d), RATTLE_ERR_NOT_BUILT);
    /* the parameter check of the calibration path (rattle_gear_coef_init) says the same */
    const rattle_gear_params_t kin = {.rms_ref = 1000000u,
                                      .pinion_ratio = 65536u,
                                      .rb_wheel = 46985u,
                                      .rb_pinion = 46985u,
                                      .half_backlash = 50000u,
                                      .zeta = 60000u,
                                      .stiffness = 240000000u,
                                      .inertia_w = 1160000u,
                                      .impact_model = (uint8_t)RATTLE_IMPACT_KINEMATIC};
    TT_EQ(rattle_gear_check(&kin, &d), RATTLE_ERR_NOT_BUILT);
    TT_EQ(d.field, RATTLE_FIELD_IMPACT_MODEL);
    TT_EQ(rattle_gear_check(&kin, NULL), RATTLE_ERR_NOT_BUILT);
    copy.pair[0].impact_model = (uint8_t)RATTLE_IMPACT_PAPER;
    TT_EQ(rattle_calib_seal(&copy), RATTLE_OK);
    TT_EQ(rattle_calib_verify(&copy, &d), RATTLE_OK);
    rattle_impact_in_t in;
    memset(&in, 0, sizeof in);
    in.v_amp = (uint64_t)1 << 32; /* 1 m/s */
    in.omega = (uint64_t)200 << 32;
    in.a_w = (uint64_t)20 << 32;
    in.backlash_q64 = replay_calib.pair[0].backlash_q64;
    in.zeta_q30 = 1u << 26;
    in.omega_n = replay_calib.pair[0].omega_n;
    rattle_impact_t im;
    TT_EQ(rattle_impact_eval(&in, (uint8_t)RATTLE_IMPACT_KINEMATIC, &im), RATTLE_ERR_NOT_BUILT);
    TT_EQ(im.v_d, 0);
    TT_EQ(rattle_impact_eval(&in, (uint8_t)RATTLE_IMPACT_REBOUND, &im), RATTLE_OK);
    TT_CHECK(im.v_d > 0u);
    TT_EQ(rattle_impact_eval(&in, (uint8_t)RATTLE_IMPACT_PAPER, &im), RATTLE_OK);
    TT_CHECK(im.v_d > 0u);
}

/* An image copied to an address that is not a multiple of its alignment (a flashing tool's
 * offset): refused with RATTLE_ERR_ALIGN before any read, where rattle_calib_crc's LDRD / LDM
 * used to HardFault; the ECU application does not start. */
static uint8_t shifted[sizeof(rattle_calib_t) + 8u] __attribute__((aligned(8)));

static void test_misaligned_refused(void)
{
    rattle_diag_t d;
    uint32_t refused = 0u;
    for (size_t off = 1u; off < 8u; off++) {
        memcpy(&shifted[off], &replay_calib, sizeof replay_calib);
        const rattle_calib_t *k = (const rattle_calib_t *)(const void *)&shifted[off];
        refused += (rattle_calib_verify(k, &d) == RATTLE_ERR_ALIGN) ? 1u : 0u;
        TT_EQ(rattle_ecu_init(&ecu, k, no_send, NULL, &d), RATTLE_ERR_ALIGN);
    }
    tt_note("misaligned offsets refused (of 7)", (int64_t)refused);
    TT_EQ(refused, 7);
    TT_EQ(d.field, RATTLE_FIELD_CALIBRATION);
    memcpy(&shifted[0], &replay_calib, sizeof replay_calib);
    TT_EQ(rattle_calib_verify((const rattle_calib_t *)(const void *)&shifted[0], &d), RATTLE_OK);
}

static const tt_case_t cases[] = {
    TT_CASE(test_crc32_check_value), TT_CASE(test_kinematic_not_built),
    TT_CASE(test_image_in_flash_verifies), TT_CASE(test_corruption_rejected),
    TT_CASE(test_misaligned_refused)};

int main(void)
{
    return tt_run("calibration", cases, sizeof cases / sizeof cases[0]);
}
