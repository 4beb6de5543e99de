/* CRC8 vectors (platform.md, AUTOSAR SWS CRC) and the E2E Profile 2 protect / check state machine.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/codec.h"
#include "rattle/advanced/e2e.h"

static void test_crc8_j1850_vectors(void **state)
{
    (void)state;
    const uint8_t check[] = "123456789";
    const uint8_t v1[] = {0x00, 0x00, 0x00, 0x00};
    const uint8_t v2[] = {0xF2, 0x01, 0x83};
    const uint8_t v3[] = {0x0F, 0xAA, 0x00, 0x55};
    const uint8_t v4[] = {0xFF, 0xFF, 0xFF, 0xFF};
    assert_int_equal(rattle_crc8_j1850(check, 9), 0x4B);
    assert_int_equal(rattle_crc8_j1850(v1, sizeof v1), 0x59);
    assert_int_equal(rattle_crc8_j1850(v2, sizeof v2), 0x37);
    assert_int_equal(rattle_crc8_j1850(v3, sizeof v3), 0x79);
    assert_int_equal(rattle_crc8_j1850(v4, sizeof v4), 0x74);
    /* chaining over split blocks equals one shot */
    uint8_t c = rattle_crc8_j1850_update(RATTLE_CRC8_J1850_INIT, check, 4);
    c = rattle_crc8_j1850_update(c, check + 4, 5);
    assert_int_equal(c ^ RATTLE_CRC8_XOROUT, 0x4B);
    /* Profile 1 form: start 0, no xorout; over zero bytes -> 0 */
    assert_int_equal(rattle_crc8_j1850_update(0x00, v1, 4), 0x00);
    assert_int_equal(rattle_crc8_j1850(NULL, 0), 0x00); /* 0xFF ^ 0xFF */
}

static void test_crc8h2f_vectors(void **state)
{
    (void)state;
    const uint8_t check[] = "123456789";
    const uint8_t v1[] = {0x00, 0x00, 0x00, 0x00};
    const uint8_t v2[] = {0xF2, 0x01, 0x83};
    const uint8_t v3[] = {0x0F, 0xAA, 0x00, 0x55};
    const uint8_t v4[] = {0xFF, 0xFF, 0xFF, 0xFF};
    assert_int_equal(rattle_crc8h2f(check, 9), 0xDF);
    assert_int_equal(rattle_crc8h2f(v1, sizeof v1), 0x12);
    assert_int_equal(rattle_crc8h2f(v2, sizeof v2), 0xC2);
    assert_int_equal(rattle_crc8h2f(v3, sizeof v3), 0xC6);
    assert_int_equal(rattle_crc8h2f(v4, sizeof v4), 0x6C);
    uint8_t c = rattle_crc8h2f_update(RATTLE_CRC8_J1850_INIT, check, 3);
    c = rattle_crc8h2f_update(c, check + 3, 6);
    assert_int_equal(c ^ RATTLE_CRC8_XOROUT, 0xDF);
}

/* Reference CRC8H2F written independently (LSB-table-free, polynomial division on a 16-bit
 * register) to check the P2 CRC definition: bytes 1..len-1 then the data ID. */
static uint8_t ref_h2f(const uint8_t *d, size_t n)
{
    unsigned reg = 0xFFu;
    for (size_t i = 0; i < n; i++) {
        reg ^= d[i];
        for (int b = 0; b < 8; b++) {
            reg = (reg & 0x80u) ? ((reg << 1) ^ 0x2Fu) & 0xFFu : (reg << 1) & 0xFFu;
        }
    }
    return (uint8_t)(reg ^ 0xFFu);
}

static const rattle_e2e_p2_config_t cfg = {{0x10, 0x21, 0x32, 0x43, 0x54, 0x65, 0x76, 0x87, 0x98,
                                            0xA9, 0xBA, 0xCB, 0xDC, 0xED, 0xFE, 0x0F},
                                           8};

static void frame_with_counter(uint8_t counter, uint8_t fill, uint8_t out[8])
{
    for (int i = 0; i < 8; i++) {
        out[i] = (uint8_t)(fill + i);
    }
    out[1] = (uint8_t)(0xA0u); /* high nibble belongs to the message */
    assert_int_equal(rattle_e2e_p2_protect(&cfg, counter, out, 8), RATTLE_OK);
}

/* Bitwise reference (MSB first, no reflection): the library's table-driven CRCs must equal it for
 * every running value and every byte (all 256 table entries, each reached from 256 states), and
 * over the vector strings of platform.md. */
static uint8_t ref_crc8_bitwise(uint8_t crc, uint8_t poly, const uint8_t *data, size_t len)
{
    for (size_t i = 0; i < len; i++) {
        crc = (uint8_t)(crc ^ data[i]);
        for (unsigned b = 0; b < 8u; b++) {
            unsigned next = ((unsigned)crc << 1) & 0xFFu;
            if ((crc & 0x80u) != 0u) {
                next ^= poly;
            }
            crc = (uint8_t)next;
        }
    }
    return crc;
}

static void test_crc8_table_vs_bitwise(void **state)
{
    (void)state;
    unsigned checked = 0;
    for (unsigned c = 0; c < 256u; c++) {
        for (unsigned b = 0; b < 256u; b++) {
            uint8_t d = (uint8_t)b;
            assert_int_equal(rattle_crc8h2f_update((uint8_t)c, &d, 1),
                             ref_crc8_bitwise((uint8_t)c, 0x2Fu, &d, 1));
            assert_int_equal(rattle_crc8_j1850_update((uint8_t)c, &d, 1),
                             ref_crc8_bitwise((uint8_t)c, 0x1Du, &d, 1));
            checked++;
        }
    }
    assert_int_equal(checked, 65536u);
    const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    const uint8_t v1[] = {0x00, 0x00, 0x00, 0x00};
    const uint8_t v2[] = {0xF2, 0x01, 0x83};
    const uint8_t v3[] = {0x0F, 0xAA, 0x00, 0x55};
    const uint8_t v4[] = {0xFF, 0xFF, 0xFF, 0xFF};
    const uint8_t *vec[] = {check, v1, v2, v3, v4};
    const size_t len[] = {sizeof check, sizeof v1, sizeof v2, sizeof v3, sizeof v4};
    for (unsigned i = 0; i < 5u; i++) {
        assert_int_equal(rattle_crc8h2f(vec[i], len[i]),
                         ref_crc8_bitwise(0xFFu, 0x2Fu, vec[i], len[i]) ^ 0xFFu);
        assert_int_equal(rattle_crc8_j1850(vec[i], len[i]),
                         ref_crc8_bitwise(0xFFu, 0x1Du, vec[i], len[i]) ^ 0xFFu);
    }
    /* the reference itself reproduces the catalogue check values */
    assert_int_equal(ref_crc8_bitwise(0xFFu, 0x2Fu, check, 9) ^ 0xFFu, 0xDF);
    assert_int_equal(ref_crc8_bitwise(0xFFu, 0x1Du, check, 9) ^ 0xFFu, 0x4B);
}

static void test_p2_protect_layout(void **state)
{
    (void)state;
    for (uint8_t ctr = 0; ctr < 16; ctr++) {
        uint8_t d[8];
        frame_with_counter(ctr, 0x31, d);
        assert_int_equal(d[1], 0xA0u | ctr); /* counter in low nibble, high nibble kept */
        uint8_t buf[8];
        memcpy(buf, &d[1], 7);
        buf[7] = cfg.data_id_list[ctr];
        assert_int_equal(d[0], ref_h2f(buf, 8));
        assert_int_equal(rattle_e2e_p2_crc(&cfg, d, 8), d[0]);
    }
    uint8_t d[8] = {0};
    assert_int_equal(rattle_e2e_p2_protect(&cfg, 16, d, 8), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_e2e_p2_protect(&cfg, 0, d, 7), RATTLE_ERR_LENGTH);
    assert_int_equal(rattle_e2e_p2_protect(NULL, 0, d, 8), RATTLE_ERR_NULL);
    assert_int_equal(rattle_e2e_p2_protect(&cfg, 0, NULL, 8), RATTLE_ERR_NULL);
}

static rattle_e2e_p2_status_t feed(rattle_e2e_p2_rx_t *rx, uint8_t counter)
{
    uint8_t d[8];
    frame_with_counter(counter, 0x55, d);
    return rattle_e2e_p2_check(&cfg, rx, d, 8);
}

static void test_p2_transitions(void **state)
{
    (void)state;
    rattle_e2e_p2_rx_t rx;
    assert_int_equal(rattle_e2e_p2_rx_init(&rx, 3), RATTLE_OK);
    assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, NULL, 0), RATTLE_E2E_P2_NO_NEW_DATA);
    assert_int_equal(feed(&rx, 7), RATTLE_E2E_P2_INITIAL);
    assert_int_equal(feed(&rx, 8), RATTLE_E2E_P2_OK);
    assert_int_equal(rx.lost, 0);
    assert_int_equal(feed(&rx, 8), RATTLE_E2E_P2_REPEATED);
    assert_int_equal(feed(&rx, 9), RATTLE_E2E_P2_OK); /* repeat did not move the reference */
    assert_int_equal(feed(&rx, 11), RATTLE_E2E_P2_OK_SOME_LOST);
    assert_int_equal(rx.lost, 1);
    assert_int_equal(feed(&rx, 14), RATTLE_E2E_P2_OK_SOME_LOST); /* delta 3 = max */
    assert_int_equal(rx.lost, 2);
    assert_int_equal(feed(&rx, 15), RATTLE_E2E_P2_OK);
    assert_int_equal(feed(&rx, 0), RATTLE_E2E_P2_OK);             /* wrap 15 -> 0 */
    assert_int_equal(feed(&rx, 4), RATTLE_E2E_P2_WRONG_SEQUENCE); /* delta 4 > 3 */
    assert_int_equal(rx.lost, 0);
    assert_int_equal(feed(&rx, 5), RATTLE_E2E_P2_OK); /* resynchronised on 4 */
    /* CRC error: state kept */
    uint8_t d[8];
    frame_with_counter(6, 0x55, d);
    d[5] ^= 0x01;
    assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, d, 8), RATTLE_E2E_P2_WRONG_CRC);
    assert_int_equal(rx.status, RATTLE_E2E_P2_WRONG_CRC);
    assert_int_equal(feed(&rx, 6), RATTLE_E2E_P2_OK);
    /* wrong length counts as a CRC failure in the state machine, state kept */
    frame_with_counter(7, 0x55, d);
    assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, d, 7), RATTLE_E2E_P2_WRONG_CRC);
    assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, NULL, 8), RATTLE_E2E_P2_NO_NEW_DATA);
    assert_int_equal(feed(&rx, 7), RATTLE_E2E_P2_OK);
    /* NULL config / state */
    assert_int_equal(rattle_e2e_p2_check(NULL, &rx, d, 8), RATTLE_E2E_P2_WRONG_CRC);
    assert_int_equal(rattle_e2e_p2_check(&cfg, NULL, d, 8), RATTLE_E2E_P2_WRONG_CRC);
}

/* Every (last counter, new counter, max_delta) against the documented rule. */
static void test_p2_exhaustive(void **state)
{
    (void)state;
    for (uint8_t md = 1; md <= 15; md++) {
        for (uint8_t last = 0; last < 16; last++) {
            for (uint8_t next = 0; next < 16; next++) {
                rattle_e2e_p2_rx_t rx;
                assert_int_equal(rattle_e2e_p2_rx_init(&rx, md), RATTLE_OK);
                assert_int_equal(feed(&rx, last), RATTLE_E2E_P2_INITIAL);
                int delta = (next - last + 16) % 16;
                rattle_e2e_p2_status_t want = delta == 0    ? RATTLE_E2E_P2_REPEATED
                                              : delta == 1  ? RATTLE_E2E_P2_OK
                                              : delta <= md ? RATTLE_E2E_P2_OK_SOME_LOST
                                                            : RATTLE_E2E_P2_WRONG_SEQUENCE;
                assert_int_equal(feed(&rx, next), want);
                assert_int_equal(rx.lost,
                                 (want == RATTLE_E2E_P2_OK || want == RATTLE_E2E_P2_OK_SOME_LOST)
                                     ? delta - 1
                                     : 0);
                assert_int_equal(rattle_e2e_p2_usable(want),
                                 want == RATTLE_E2E_P2_OK || want == RATTLE_E2E_P2_OK_SOME_LOST);
            }
        }
    }
}

/* CRC8 detects every single-bit and every 2-bit error in 8-byte frames? Single-bit: always
 * (any CRC with >1 term). Check all 64 single-bit flips of bytes 1..7 and byte 0. */
static void test_p2_single_bit_errors(void **state)
{
    (void)state;
    for (uint8_t ctr = 0; ctr < 16; ctr++) {
        uint8_t d[8];
        frame_with_counter(ctr, (uint8_t)(ctr * 17u), d);
        for (unsigned bit = 0; bit < 64; bit++) {
            uint8_t e[8];
            memcpy(e, d, 8);
            e[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            rattle_e2e_p2_rx_t rx;
            assert_int_equal(rattle_e2e_p2_rx_init(&rx, 1), RATTLE_OK);
            assert_int_equal(rattle_e2e_p2_check(&cfg, &rx, e, 8), RATTLE_E2E_P2_WRONG_CRC);
        }
    }
}

static void test_p2_init_and_names(void **state)
{
    (void)state;
    rattle_e2e_p2_rx_t rx;
    assert_int_equal(rattle_e2e_p2_rx_init(NULL, 1), RATTLE_ERR_NULL);
    assert_int_equal(rattle_e2e_p2_rx_init(&rx, 0), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_e2e_p2_rx_init(&rx, 16), RATTLE_ERR_ABOVE_MAX);
    assert_string_equal(rattle_e2e_p2_status_str(RATTLE_E2E_P2_OK_SOME_LOST), "OK_SOME_LOST");
    assert_string_equal(rattle_e2e_p2_status_str(RATTLE_E2E_P2_WRONG_SEQUENCE), "WRONG_SEQUENCE");
    assert_string_equal(rattle_e2e_p2_status_str((rattle_e2e_p2_status_t)0x7F), "UNKNOWN");
    assert_int_equal(rattle_e2e_p2_err(RATTLE_E2E_P2_OK), RATTLE_OK);
    assert_int_equal(rattle_e2e_p2_err(RATTLE_E2E_P2_INITIAL), RATTLE_OK);
    assert_int_equal(rattle_e2e_p2_err(RATTLE_E2E_P2_OK_SOME_LOST), RATTLE_OK);
    assert_int_equal(rattle_e2e_p2_err(RATTLE_E2E_P2_REPEATED), RATTLE_ERR_SEQUENCE);
    assert_int_equal(rattle_e2e_p2_err(RATTLE_E2E_P2_WRONG_SEQUENCE), RATTLE_ERR_SEQUENCE);
    assert_int_equal(rattle_e2e_p2_err(RATTLE_E2E_P2_WRONG_CRC), RATTLE_ERR_CRC);
    assert_int_equal(rattle_e2e_p2_err(RATTLE_E2E_P2_NO_NEW_DATA), RATTLE_ERR_STALE);
}

/* The contract's data-ID lists are unique across every (message, counter): a frame re-labelled
 * with another ID of the contract never passes the CRC. */
static void test_contract_data_ids_unique(void **state)
{
    (void)state;
    unsigned seen[256] = {0};
    for (unsigned s = 0; s < RATTLE_CODEC_SLOT_COUNT; s++) {
        const rattle_e2e_p2_config_t *c = rattle_codec_e2e_config((rattle_codec_slot_t)s);
        assert_non_null(c);
        assert_int_equal(c->data_length, 8);
        for (unsigned i = 0; i < 16; i++) {
            seen[c->data_id_list[i]]++;
            assert_int_equal(seen[c->data_id_list[i]], 1);
        }
    }
    /* masquerade: the same payload protected for slot a fails the CRC of every other slot */
    for (unsigned a = 0; a < RATTLE_CODEC_SLOT_COUNT; a++) {
        for (uint8_t ctr = 0; ctr < 16; ctr++) {
            uint8_t d[8] = {0, 0, 1, 2, 3, 4, 5, 6};
            assert_int_equal(
                rattle_e2e_p2_protect(rattle_codec_e2e_config((rattle_codec_slot_t)a), ctr, d, 8),
                RATTLE_OK);
            for (unsigned b = 0; b < RATTLE_CODEC_SLOT_COUNT; b++) {
                if (b != a) {
                    assert_int_not_equal(
                        rattle_e2e_p2_crc(rattle_codec_e2e_config((rattle_codec_slot_t)b), d, 8),
                        d[0]);
                }
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc8_j1850_vectors),
        cmocka_unit_test(test_crc8h2f_vectors),
        cmocka_unit_test(test_p2_protect_layout),
        cmocka_unit_test(test_p2_transitions),
        cmocka_unit_test(test_p2_exhaustive),
        cmocka_unit_test(test_p2_single_bit_errors),
        cmocka_unit_test(test_p2_init_and_names),
        cmocka_unit_test(test_contract_data_ids_unique),
        cmocka_unit_test(test_crc8_table_vs_bitwise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
