/* libFuzzer target: the edge input (toothed wheel) fed arbitrary configurations and edge streams.
 * Input: 16 bytes of configuration, then records {op, 4-byte value}. Most records are edges of a
 * wheel model (the configured teeth and gap, a firing-order speed fluctuation of a depth from the
 * configuration, jitter and speed steps from the value), so that the stream reaches sync, blocks,
 * windows and learning; the others are raw intervals, absolute timestamps, duplicates, idle,
 * lost, reset, learn and get. Invariants: no crash or UB; init rejects a bad configuration with a
 * field and a reason and the object then refuses work; every call returns one of its documented
 * codes; outputs are zero unless VALID; a valid delta_omega is non-negative and omega_m lies
 * within the configured plausible range; the accepted-edge counter never decreases. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/edge.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void config_from(const uint8_t *d, rattle_edge_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    const uint32_t raw = rd32(&d[0]);
    /* mostly in range; odd first byte: the raw value (often out of range) */
    cfg->clock_hz = ((d[0] & 1u) != 0u) ? raw : (RATTLE_EDGE_CLOCK_MIN + raw % 79000001u);
    cfg->teeth = d[4];
    cfg->gap = (uint8_t)(d[5] & 3u);
    cfg->cylinders = (uint8_t)(d[6] % 18u);
    cfg->strokes = ((d[7] & 0x80u) != 0u) ? d[7] : (((d[7] & 1u) != 0u) ? 2u : 4u);
    const uint32_t lo = 1u + (uint32_t)(d[8] | (d[9] << 8)) % 600u;
    const uint32_t hi = lo + 1u + (uint32_t)(d[10] | (d[11] << 8)) % 700u;
    cfg->speed_min = (rattle_q16_t)(lo << 16);
    cfg->speed_max = (rattle_q16_t)(hi << 16);
    cfg->win_blocks = (uint8_t)(d[12] % 18u);
    cfg->settle_blocks = (uint8_t)(d[13] % 18u);
    cfg->learn_shift = (uint8_t)(d[14] % 12u);
}

static void check_out(const rattle_edge_t *e, const rattle_edge_config_t *cfg)
{
    rattle_est_out_t out;
    const rattle_err_t g = rattle_edge_get(e, &out);
    if (g == RATTLE_OK) {
        if ((out.state != RATTLE_EST_VALID) || (out.delta_omega < 0) ||
            (out.omega_m < cfg->speed_min) || (out.omega_m > cfg->speed_max)) {
            abort();
        }
    } else if ((g != RATTLE_ERR_NOT_READY) || (out.state == RATTLE_EST_VALID) ||
               (out.omega_m != 0) || (out.delta_omega != 0)) {
        abort();
    }
}

static void must_ok(rattle_err_t e)
{
    if (e != RATTLE_OK) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 16u) {
        return 0;
    }
    rattle_edge_config_t cfg;
    config_from(data, &cfg);
    rattle_edge_t e;
    rattle_diag_t diag;
    if (rattle_edge_init(&e, &cfg, &diag) != RATTLE_OK) {
        if ((diag.field == RATTLE_FIELD_NONE) || (diag.why == RATTLE_OK)) {
            abort();
        }
        const uint32_t ts = 0;
        rattle_est_out_t out;
        if ((rattle_edge_push(&e, &ts, 1) != RATTLE_ERR_STATE) ||
            (rattle_edge_idle(&e, 0) != RATTLE_ERR_STATE) ||
            (rattle_edge_lost(&e) != RATTLE_ERR_STATE) ||
            (rattle_edge_reset(&e) != RATTLE_ERR_STATE) ||
            (rattle_edge_get(&e, &out) != RATTLE_ERR_STATE)) {
            abort();
        }
        return 0;
    }
    /* the wheel model: mid-range speed, counts per pitch = 2 pi f_clk / (teeth omega) */
    const uint64_t mid = ((uint64_t)(uint32_t)cfg.speed_min + (uint32_t)cfg.speed_max) / 2u;
    uint64_t pitch = ((uint64_t)cfg.clock_hz * 411775u) / ((uint64_t)cfg.teeth * mid);
    const uint32_t depth = data[15]; /* fluctuation: +-depth / 2048 of the pitch (0 .. 12.5 %) */
    /* firing-order phase per tooth position, 2^16 = one excitation period */
    const uint32_t dph =
        (uint32_t)((2u * cfg.cylinders * 65536u) / ((uint32_t)cfg.teeth * cfg.strokes));
    const uint32_t present = (uint32_t)cfg.teeth - cfg.gap;
    uint32_t ts = rd32(&data[0]) ^ 0x5A5A5A5Au; /* any start, wrapping included */
    uint32_t tooth = 0;
    uint32_t ph = 0;
    uint32_t edges = 0;
    uint32_t buf[32];
    uint32_t nbuf = 0;
    for (size_t off = 16; off + 5u <= size; off += 5u) {
        const uint8_t op = data[off];
        const uint32_t v = rd32(&data[off + 1]);
        if (op < 0xC0u) {
            /* a wheel edge: triangle fluctuation of the given depth, jitter, speed steps */
            const int32_t tri = (int32_t)((ph >> 6) & 1023u) - 512; /* -512 .. 511 */
            const int32_t tw = (tri < 0) ? -tri : tri;              /* 0 .. 512 */
            int64_t dt =
                (int64_t)pitch * (1024 * 1024 + (int64_t)depth * (2 * tw - 512)) / (1024 * 1024);
            dt += (int8_t)(v & 0xFFu);
            if ((op & 0x20u) != 0u) {
                /* a speed step of up to +-1/8 of the pitch, kept */
                pitch = (uint64_t)((int64_t)pitch + (int64_t)pitch * (int8_t)(v >> 8) / 1024);
                pitch = (pitch < 1u) ? 1u : ((pitch > 0x7FFFFFFFu) ? 0x7FFFFFFFu : pitch);
            }
            const uint32_t n_pitch =
                ((cfg.gap != 0u) && (tooth + 1u == present)) ? cfg.gap + 1u : 1u;
            ts += (uint32_t)(dt < 1 ? 1 : dt) * n_pitch;
            tooth = (tooth + 1u == present) ? 0u : tooth + 1u;
            ph += dph * n_pitch;
            buf[nbuf++] = ts;
            if ((nbuf == 32u) || ((op & 0x40u) != 0u)) {
                must_ok(rattle_edge_push(&e, buf, nbuf));
                nbuf = 0;
            }
            continue;
        }
        if (nbuf > 0u) {
            must_ok(rattle_edge_push(&e, buf, nbuf));
            nbuf = 0;
        }
        if (op < 0xE0u) {
            ts += v; /* a raw interval: zero, huge, or backwards through the wrap */
            must_ok(rattle_edge_push(&e, &ts, 1));
        } else if (op < 0xF0u) {
            ts = v;
            must_ok(rattle_edge_push(&e, &ts, 1));
        } else if (op == 0xF0u) {
            must_ok(rattle_edge_idle(&e, ts + v));
        } else if (op == 0xF1u) {
            must_ok(rattle_edge_reset(&e));
        } else if (op == 0xF2u) {
            must_ok(rattle_edge_lost(&e));
        } else if (op == 0xF3u) {
            const rattle_err_t l = rattle_edge_learn(&e, (uint8_t)(v & 1u));
            if (l != ((cfg.learn_shift == 0u) ? RATTLE_ERR_STATE : RATTLE_OK)) {
                abort();
            }
        } else if (op == 0xF4u) {
            must_ok(rattle_edge_push(&e, &ts, 1)); /* a duplicate */
        } else {
            check_out(&e, &cfg);
        }
        rattle_est_out_t out;
        const rattle_err_t g = rattle_edge_get(&e, &out);
        if (((g != RATTLE_OK) && (g != RATTLE_ERR_NOT_READY)) || (out.counters.samples < edges)) {
            abort();
        }
        edges = out.counters.samples;
    }
    if (nbuf > 0u) {
        must_ok(rattle_edge_push(&e, buf, nbuf));
    }
    check_out(&e, &cfg);
    return 0;
}
