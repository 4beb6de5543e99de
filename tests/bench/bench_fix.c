/* callgrind driver for the fixed-point math (fix.h) against the double reference (ref_fix.h).
 * Usage: bench_fix GROUP   (GROUP: mul div udiv sqrt isqrt log2 exp2 expneg sincos sincos_fast
 * asin). Runs BENCH_N calls of the fixed-point function over varied inputs, then
 * rattle_bench_phase_end(), then BENCH_N calls of the reference. Inputs are prepared before. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "bench_support.h"
#include "rattle/advanced/fix.h"
#include "rattle_ref/ref_fix.h"

#define BENCH_N 4096

static uint32_t in_a[BENCH_N];
static uint32_t in_b[BENCH_N];
static double in_da[BENCH_N];
static double in_db[BENCH_N];

static void prepare(uint32_t seed)
{
    uint64_t s = seed;
    for (int i = 0; i < BENCH_N; i++) {
        s = s * 6364136223846793005u + 1442695040888963407u;
        in_a[i] = (uint32_t)(s >> 32);
        s = s * 6364136223846793005u + 1442695040888963407u;
        in_b[i] = (uint32_t)(s >> 32);
    }
}

static int run(const char *g)
{
    uint64_t acc = 0u;
    prepare(12345u);
    if (strcmp(g, "mul") == 0) {
        for (int i = 0; i < BENCH_N; i++) {
            in_da[i] = rattle_ref_from_q16((int32_t)in_a[i]);
            in_db[i] = rattle_ref_from_q16((int32_t)(in_b[i] >> 12));
        }
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint32_t)rattle_q16_mul((int32_t)in_a[i], (int32_t)(in_b[i] >> 12));
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint64_t)rattle_ref_mul(in_da[i], in_db[i]);
        }
    } else if ((strcmp(g, "div") == 0) || (strcmp(g, "udiv") == 0)) {
        const int u = (strcmp(g, "udiv") == 0);
        for (int i = 0; i < BENCH_N; i++) {
            in_da[i] = (double)in_a[i];
            in_db[i] = (double)(in_b[i] | 1u);
        }
        for (int i = 0; i < BENCH_N; i++) {
            if (u) {
                uint64_t q = 0u;
                (void)rattle_udiv_q64(in_a[i], in_b[i] | 1u, 16u, &q);
                acc += q;
            } else {
                int32_t q = 0;
                (void)rattle_div_q((int64_t)(int32_t)in_a[i], (int64_t)(in_b[i] | 1u), 16u, &q);
                acc += (uint32_t)q;
            }
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint64_t)rattle_ref_div(in_da[i], in_db[i], 16u);
        }
    } else if ((strcmp(g, "sqrt") == 0) || (strcmp(g, "isqrt") == 0)) {
        const int is = (strcmp(g, "isqrt") == 0);
        for (int i = 0; i < BENCH_N; i++) {
            in_da[i] = rattle_ref_from_uq(in_a[i], 16u);
        }
        for (int i = 0; i < BENCH_N; i++) {
            acc += is ? rattle_isqrt64(((uint64_t)in_a[i] << 32) | in_b[i])
                      : rattle_sqrt_uq(in_a[i], 16u);
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint64_t)rattle_ref_sqrt(in_da[i]);
        }
    } else if (strcmp(g, "log2") == 0) {
        for (int i = 0; i < BENCH_N; i++) {
            in_da[i] = rattle_ref_from_uq(in_a[i] | 1u, 16u);
        }
        for (int i = 0; i < BENCH_N; i++) {
            rattle_log2_t l = 0;
            (void)rattle_log2_uq(in_a[i] | 1u, 16u, &l);
            acc += (uint32_t)l;
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint64_t)(rattle_ref_log2(in_da[i]) + 64.0);
        }
    } else if (strcmp(g, "exp2") == 0) {
        for (int i = 0; i < BENCH_N; i++) {
            in_a[i] = in_a[i] >> 6; /* y in [0, 64) */
            in_da[i] = rattle_ref_from_log2((int32_t)in_a[i]) - 32.0;
        }
        for (int i = 0; i < BENCH_N; i++) {
            uint64_t o = 0u;
            (void)rattle_exp2_uq((int32_t)in_a[i] - 32 * RATTLE_LOG2_ONE, 16u, &o);
            acc += o;
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint64_t)rattle_ref_exp2(in_da[i]);
        }
    } else if (strcmp(g, "expneg") == 0) {
        for (int i = 0; i < BENCH_N; i++) {
            in_a[i] = in_a[i] % (20u * 65536u);
            in_da[i] = -rattle_ref_from_q16((int32_t)in_a[i]);
        }
        for (int i = 0; i < BENCH_N; i++) {
            rattle_q30_t o = 0;
            (void)rattle_exp_neg_q16(-(int32_t)in_a[i], &o);
            acc += (uint32_t)o;
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint64_t)(rattle_ref_exp(in_da[i]) * 1e9);
        }
    } else if ((strcmp(g, "sincos") == 0) || (strcmp(g, "sincos_fast") == 0)) {
        const int fast = (strcmp(g, "sincos_fast") == 0);
        for (int i = 0; i < BENCH_N; i++) {
            in_da[i] = rattle_ref_from_angle(in_a[i]);
        }
        for (int i = 0; i < BENCH_N; i++) {
            rattle_q31_t s = 0;
            rattle_q31_t c = 0;
            if (fast) {
                rattle_sincos_fast_q31(in_a[i], &s, &c);
            } else {
                rattle_sincos_q31(in_a[i], &s, &c);
            }
            acc += (uint32_t)(s ^ c);
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            double s = 0.0;
            double c = 0.0;
            rattle_ref_sincos_turns(in_da[i], &s, &c);
            acc += (uint64_t)((s + c + 2.0) * 1e9);
        }
    } else if (strcmp(g, "asin") == 0) {
        for (int i = 0; i < BENCH_N; i++) {
            in_a[i] = (uint32_t)((int32_t)(in_a[i] % (2u * 0x40000000u)) - 0x40000000);
            in_da[i] = rattle_ref_from_q30((int32_t)in_a[i]);
        }
        for (int i = 0; i < BENCH_N; i++) {
            int32_t p = 0;
            (void)rattle_asin_q30((int32_t)in_a[i], &p);
            acc += (uint32_t)p;
        }
        rattle_bench_phase_end();
        for (int i = 0; i < BENCH_N; i++) {
            acc += (uint64_t)((rattle_ref_asin_turns(in_da[i]) + 1.0) * 1e9);
        }
    } else {
        fprintf(stderr, "bench_fix: unknown group %s\n", g);
        return 2;
    }
    rattle_bench_sink_u64(acc);
    printf("bench_fix %s: %d calls each (checksum %llu)\n", g, BENCH_N, (unsigned long long)acc);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: bench_fix GROUP\n");
        return 2;
    }
    return run(argv[1]);
}
