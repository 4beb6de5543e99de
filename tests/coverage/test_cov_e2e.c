/* Coverage of rattle/advanced/e2e.h through the public API: configurations whose data_length lies
 * outside the documented 2 .. 8 are refused by protect (RATTLE_ERR_LENGTH, payload untouched) and
 * by check (WRONG_CRC, receiver state kept), and rattle_e2e_p2_usable() for every status. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/advanced/e2e.h"

static void make_cfg(rattle_e2e_p2_config_t *cfg, uint8_t len)
{
    for (unsigned i = 0u; i < 16u; i++) {
        cfg->data_id_list[i] = (uint8_t)(0x30u + i);
    }
    cfg->data_length = len;
}

static void test_length_outside_profile(void **state)
{
    (void)state;
    const uint8_t lens[] = {0u, 1u, 9u, 255u};
    for (size_t i = 0; i < sizeof(lens) / sizeof(lens[0]); i++) {
        rattle_e2e_p2_config_t cfg;
        make_cfg(&cfg, lens[i]);
        uint8_t data[16];
        memset(data, 0xA5, sizeof(data));
        assert_int_equal(rattle_e2e_p2_protect(&cfg, 3u, data, lens[i]), RATTLE_ERR_LENGTH);
        for (size_t j = 0; j < sizeof(data); j++) {
            assert_int_equal(data[j], 0xA5u);
        }
        rattle_e2e_p2_rx_t rx;
        assert_int_equal(rattle_e2e_p2_rx_init(&rx, 2u), RATTLE_OK);
        rattle_e2e_p2_rx_t before = rx;
        assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, data, lens[i]), RATTLE_E2E_P2_WRONG_CRC);
        assert_int_equal(rx.status, RATTLE_E2E_P2_WRONG_CRC);
        assert_int_equal(rx.waiting, before.waiting);
        assert_int_equal(rx.last, before.last);
        assert_int_equal(rx.max_delta, before.max_delta);
    }
    /* a valid length in the same configuration works, then a length mismatch is refused */
    rattle_e2e_p2_config_t cfg;
    make_cfg(&cfg, 8u);
    uint8_t data[8] = {0};
    assert_int_equal(rattle_e2e_p2_protect(&cfg, 3u, data, 8u), RATTLE_OK);
    rattle_e2e_p2_rx_t rx;
    assert_int_equal(rattle_e2e_p2_rx_init(&rx, 2u), RATTLE_OK);
    assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, data, 8u), RATTLE_E2E_P2_INITIAL);
    assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, data, 9u), RATTLE_E2E_P2_WRONG_CRC);
    assert_int_equal(rx.last, 3u);
}

static void test_usable_every_status(void **state)
{
    (void)state;
    assert_true(rattle_e2e_p2_usable(RATTLE_E2E_P2_OK));
    assert_true(rattle_e2e_p2_usable(RATTLE_E2E_P2_OK_SOME_LOST));
    assert_true(rattle_e2e_p2_usable(RATTLE_E2E_P2_INITIAL));
    assert_false(rattle_e2e_p2_usable(RATTLE_E2E_P2_NO_NEW_DATA));
    assert_false(rattle_e2e_p2_usable(RATTLE_E2E_P2_WRONG_CRC));
    assert_false(rattle_e2e_p2_usable(RATTLE_E2E_P2_REPEATED));
    assert_false(rattle_e2e_p2_usable(RATTLE_E2E_P2_WRONG_SEQUENCE));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_length_outside_profile),
        cmocka_unit_test(test_usable_every_status),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
