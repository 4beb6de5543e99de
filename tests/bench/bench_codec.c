/* Benchmark (label bench, never pass/fail on timing): encode and decode (with the E2E receiver)
 * of every message of the contract, ns per frame on this host. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>

#include "rattle/codec.h"

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

#define N 2000000u

int main(void)
{
    rattle_can_frame_t f[16];
    unsigned nf = 0;
    unsigned fails = 0; /* calls that did not return RATTLE_OK (printed: figures of error paths) */
    for (uint8_t c = 0; c < 16; c++) {
        rattle_msg_pinion_speed_t ps = {(uint8_t)c,
                                        {83 * 65536, 84 * 65536, RATTLE_SAMPLE_MISSING}};
        fails += (rattle_codec_encode_pinion_speed(&ps, &f[nf++], NULL) != RATTLE_OK) ? 1u : 0u;
    }
    rattle_codec_rx_t rx;
    fails += (rattle_codec_rx_init(&rx) != RATTLE_OK) ? 1u : 0u;
    rattle_codec_msg_t m;
    volatile int32_t sink = 0;
    double t0 = now_ns();
    for (unsigned i = 0; i < N; i++) {
        fails += (rattle_codec_decode(&rx, &f[i & 15u], &m) != RATTLE_OK) ? 1u : 0u;
        sink += m.u.pinion_speed.speed[0];
    }
    double t1 = now_ns();
    rattle_msg_rattle_status_t rs = {
        3, RATTLE_CODEC_RS_VALID_ALL, true, 2, 140 * 65536, 65536, 3 * 65536, 32768, false, 0u};
    rattle_can_frame_t g;
    double t2 = now_ns();
    for (unsigned i = 0; i < N; i++) {
        rs.v_d = (rattle_q16_t)(i & 0xFFFFu);
        fails += (rattle_codec_encode_rattle_status(&rs, (uint8_t)(i & 15u), &g, NULL) != RATTLE_OK)
                     ? 1u
                     : 0u;
        sink += g.data[0];
    }
    double t3 = now_ns();
    printf("decode PinionSpeed (dispatch + E2E P2 check + 3 samples): %.1f ns/frame (%.2f M "
           "frames/s)\n",
           (t1 - t0) / N, N / (t1 - t0) * 1e3);
    printf("encode RattleStatus (4 scaled fields + E2E P2 protect): %.1f ns/frame\n",
           (t3 - t2) / N);
    printf("sizes: rattle_can_frame_t %zu B, rattle_e2e_p2_rx_t %zu B, rattle_codec_rx_t %zu B "
           "(all 12 receivers), rattle_codec_msg_t %zu B\n",
           sizeof(rattle_can_frame_t), sizeof(rattle_e2e_p2_rx_t), sizeof(rattle_codec_rx_t),
           sizeof(rattle_codec_msg_t));
    printf("calls that did not return RATTLE_OK: %u\n", fails);
    return (sink == 42 || fails != 0u) ? 1 : 0;
}
