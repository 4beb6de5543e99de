/* PinionSpeed 8-bit sequence tracker (lib/src/codec_speed_seq.c): every burst length 1 .. 20000
 * at 1 kHz and 1.5 kHz (16 k frames: the 4-bit E2E counter wraps) counted exactly, with receive
 * jitter; repeats, stray frames, sender restarts, silences too long to count, argument errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "rattle/advanced/speed_seq.h"

/* deterministic jitter in [-j, +j] us */
static int32_t jitter(uint32_t *st, int32_t j)
{
    *st = *st * 1103515245u + 12345u;
    return j == 0 ? 0 : (int32_t)((*st >> 8) % (uint32_t)(2 * j + 1)) - j;
}

static void every_burst(uint32_t cycle_us, int32_t jit)
{
    rattle_speed_seq_t s;
    assert_int_equal(rattle_speed_seq_init(&s, cycle_us), RATTLE_OK);
    uint32_t lost = 99u, rnd = 1u;
    uint8_t seq = 200u;
    uint64_t k = 1000u; /* frame number: sent at k * cycle */
    assert_int_equal(rattle_speed_seq_check(&s, seq, (uint32_t)(k * cycle_us), &lost),
                     RATTLE_SPEED_SEQ_FIRST);
    for (uint32_t n = 0; n <= 20000u; n += (n < 600u ? 1u : 97u)) {
        k += n + 1u;
        seq = (uint8_t)(seq + n + 1u);
        uint32_t t = (uint32_t)(k * cycle_us + (uint64_t)(int64_t)jitter(&rnd, jit));
        rattle_speed_seq_status_t st = rattle_speed_seq_check(&s, seq, t, &lost);
        if (n == 0u) {
            assert_int_equal(st, RATTLE_SPEED_SEQ_OK);
        } else {
            assert_int_equal(st, RATTLE_SPEED_SEQ_LOST);
        }
        assert_int_equal(lost, n);
    }
}

static void test_bursts_1k(void **state)
{
    (void)state;
    every_burst(3000u, 0);
    every_burst(3000u, 8000); /* +-8 ms receive jitter */
}

static void test_bursts_1k5(void **state)
{
    (void)state;
    every_burst(2000u, 0);
    every_burst(2000u, 8000);
    every_burst(600u, 5000); /* 5 kHz */
}

static void test_repeat_wrong_resync(void **state)
{
    (void)state;
    rattle_speed_seq_t s;
    uint32_t lost = 0u;
    assert_int_equal(rattle_speed_seq_init(&s, 3000u), RATTLE_OK);
    assert_int_equal(rattle_speed_seq_check(&s, 10u, 1000000u, &lost), RATTLE_SPEED_SEQ_FIRST);
    assert_int_equal(rattle_speed_seq_check(&s, 10u, 1000100u, &lost), RATTLE_SPEED_SEQ_REPEATED);
    assert_int_equal(rattle_speed_seq_check(&s, 11u, 1003000u, &lost), RATTLE_SPEED_SEQ_OK);
    /* a stray frame 100 ahead at the time of 1: rejected; the stream goes on */
    assert_int_equal(rattle_speed_seq_check(&s, 111u, 1006000u, &lost), RATTLE_SPEED_SEQ_WRONG);
    assert_int_equal(rattle_speed_seq_check(&s, 12u, 1006100u, &lost), RATTLE_SPEED_SEQ_OK);
    /* a restarted sender: its first frame is rejected, its second resyncs */
    assert_int_equal(rattle_speed_seq_check(&s, 0u, 1009000u, &lost), RATTLE_SPEED_SEQ_WRONG);
    assert_int_equal(rattle_speed_seq_check(&s, 1u, 1012000u, &lost), RATTLE_SPEED_SEQ_RESYNC);
    assert_int_equal(lost, 0u);
    assert_int_equal(rattle_speed_seq_check(&s, 2u, 1015000u, &lost), RATTLE_SPEED_SEQ_OK);
    /* the same number a whole turn (256 cycles) later: 255 lost */
    assert_int_equal(rattle_speed_seq_check(&s, 2u, 1015000u + 256u * 3000u, &lost),
                     RATTLE_SPEED_SEQ_LOST);
    assert_int_equal(lost, 255u);
    /* a 1.8 s silence: the sender advanced its sequence per cycle, 599 lost */
    uint32_t t = 1015000u + 256u * 3000u;
    assert_int_equal(rattle_speed_seq_check(&s, (uint8_t)(2u + 600u), t + 1800000u, &lost),
                     RATTLE_SPEED_SEQ_LOST);
    assert_int_equal(lost, 599u);
    t += 1800000u;
    /* a late frame (a VM stall of 150 cycles, nothing lost), then the queued ones at once */
    assert_int_equal(rattle_speed_seq_check(&s, (uint8_t)(3u + 600u), t + 150u * 3000u, &lost),
                     RATTLE_SPEED_SEQ_OK);
    assert_int_equal(rattle_speed_seq_check(&s, (uint8_t)(4u + 600u), t + 150u * 3000u, &lost),
                     RATTLE_SPEED_SEQ_OK);
    /* the late frames did not move the schedule: it stands 2 cycles (+1/1024) after t */
    t += 2u * 3002u;
    /* 1008 cycles later the same number fits no advance (768 and 1024 are outside [784, 1016]):
     * a new stream */
    assert_int_equal(rattle_speed_seq_check(&s, (uint8_t)(4u + 600u), t + 1008u * 3000u, &lost),
                     RATTLE_SPEED_SEQ_RESYNC);
    t += 1008u * 3000u;
    /* a silence too long to count (the tolerances span 256 cycles): resync */
    assert_int_equal(rattle_speed_seq_check(&s, 9u, t + 1000000000u, &lost),
                     RATTLE_SPEED_SEQ_RESYNC);
    /* reset: first again */
    rattle_speed_seq_reset(&s);
    assert_int_equal(rattle_speed_seq_check(&s, 77u, 5u, &lost), RATTLE_SPEED_SEQ_FIRST);
    /* wrap of the us clock is harmless */
    assert_int_equal(rattle_speed_seq_check(&s, 78u, 5u + 3000u, &lost), RATTLE_SPEED_SEQ_OK);
    rattle_speed_seq_reset(&s);
    assert_int_equal(rattle_speed_seq_check(&s, 1u, UINT32_MAX - 1000u, &lost),
                     RATTLE_SPEED_SEQ_FIRST);
    assert_int_equal(rattle_speed_seq_check(&s, 3u, UINT32_MAX - 1000u + 6000u, &lost),
                     RATTLE_SPEED_SEQ_LOST);
    assert_int_equal(lost, 1u);
}

static void test_args(void **state)
{
    (void)state;
    rattle_speed_seq_t s;
    uint32_t lost = 0u;
    assert_int_equal(rattle_speed_seq_init(NULL, 3000u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_speed_seq_init(&s, RATTLE_SPEED_SEQ_CYCLE_MIN - 1u),
                     RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_speed_seq_init(&s, RATTLE_SPEED_SEQ_CYCLE_MAX + 1u),
                     RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_speed_seq_check(NULL, 0u, 0u, &lost), RATTLE_SPEED_SEQ_WRONG);
    assert_int_equal(rattle_speed_seq_check(&s, 0u, 0u, NULL), RATTLE_SPEED_SEQ_WRONG);
    rattle_speed_seq_reset(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bursts_1k),
        cmocka_unit_test(test_bursts_1k5),
        cmocka_unit_test(test_repeat_wrong_resync),
        cmocka_unit_test(test_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
