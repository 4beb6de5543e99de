/* The edge-fed ECU's replay (see edge_node_play.h). */
#include "edge_node_play.h"

#include <stddef.h>

#include "rattle/advanced/e2e.h"
#include "rattle/codec.h"

#define PASS_US  1000u
#define STATE_US 100000u

/* Append the decimal v at *n. */
static void put_dec(char *s, uint32_t *n, uint32_t v)
{
    char d[10];
    uint32_t k = 0u;
    do {
        d[k] = (char)('0' + (char)(v % 10u));
        k++;
        v /= 10u;
    } while (v != 0u);
    while (k > 0u) {
        k--;
        s[*n] = d[k];
        (*n)++;
    }
}

static void put_str(char *s, uint32_t *n, const char *t)
{
    while (*t != '\0') {
        s[*n] = *t;
        (*n)++;
        t++;
    }
}

static rattle_err_t enp_send(void *ctx, const rattle_can_frame_t *f, uint32_t t_us)
{
    static const char hex[] = "0123456789ABCDEF";
    enp_t *p = ctx;
    uint32_t n = 0u;
    put_str(p->line, &n, "node ");
    put_dec(p->line, &n, t_us);
    p->line[n++] = ' ';
    p->line[n++] = hex[(f->id >> 8) & 0xFu];
    p->line[n++] = hex[(f->id >> 4) & 0xFu];
    p->line[n++] = hex[f->id & 0xFu];
    p->line[n++] = '#';
    for (uint32_t i = 0u; (i < f->len) && (i < 8u); i++) {
        p->line[n++] = hex[f->data[i] >> 4];
        p->line[n++] = hex[f->data[i] & 0xFu];
    }
    p->line[n++] = '\n';
    p->line[n] = '\0';
    p->frames++;
    p->put(p->put_ctx, p->line);
    return RATTLE_OK;
}

rattle_err_t enp_init(enp_t *p, const rattle_calib_t *calib, rattle_diag_t *diag)
{
    rattle_edge_ring_init(&p->ring);
    p->t_us = 0u;
    p->frames = 0u;
    p->errors = 0u;
    p->state_ctr = 0u;
    return rattle_ecu_init_edges(&p->node, calib, enp_send, p, &p->edge, &es_config, diag);
}

/* The GearboxState frame of the bus every 100 ms: oil 70 degC, neutral, idle. */
static void enp_state(enp_t *p)
{
    const rattle_msg_gearbox_state_t m = {
        .oil_temp = 70 << 16,
        .oil_temp_valid = true,
        .trans_state = (uint8_t)RATTLE_CODEC_TRANS_NEUTRAL,
        .clutch_engaged = true,
        .idle = true,
    };
    rattle_can_frame_t f;
    if (rattle_codec_encode_gearbox_state(&m, p->state_ctr, &f, NULL) != RATTLE_OK) {
        p->errors++;
        return;
    }
    p->state_ctr = (uint8_t)((p->state_ctr + 1u) % RATTLE_E2E_P2_COUNTER_MOD);
    rattle_node_run(&p->node, p->t_us);
    rattle_node_on_frame(&p->node, &f, p->t_us);
}

static void enp_counters(enp_t *p)
{
    rattle_edge_counters_t k;
    if (rattle_edge_counters(&p->edge, &k) != RATTLE_OK) {
        p->errors++;
    }
    uint32_t n = 0u;
    put_str(p->line, &n, "node end: frames ");
    put_dec(p->line, &n, p->frames);
    put_str(p->line, &n, ", edges ");
    put_dec(p->line, &n, k.edges);
    put_str(p->line, &n, ", resets ");
    put_dec(p->line, &n, k.resets);
    put_str(p->line, &n, ", outputs ");
    put_dec(p->line, &n, k.outputs);
    put_str(p->line, &n, ", stale ");
    put_dec(p->line, &n, p->node.c.stale_speed);
    put_str(p->line, &n, ", ring drops ");
    put_dec(p->line, &n, rattle_edge_ring_dropped(&p->ring));
    p->line[n++] = '\n';
    p->line[n] = '\0';
    p->put(p->put_ctx, p->line);
}

uint32_t enp_play(enp_t *p, const es_rec_t *rec, uint32_t n)
{
    for (uint32_t i = 0u; i < n; i++) {
        const es_rec_t *r = &rec[i];
        if (r->kind == (uint32_t)ES_EDGE) {
            p->capture(p->capture_ctx, r->v);
        } else if (r->kind == (uint32_t)ES_LEARN) {
            p->errors += (rattle_edge_learn(&p->edge, (uint8_t)r->v) != RATTLE_OK) ? 1u : 0u;
        } else {
            p->t_us += PASS_US;
            if ((p->t_us % STATE_US) == 0u) {
                enp_state(p);
            }
            p->errors +=
                (rattle_ecu_edge_pass(&p->node, &p->ring, &p->edge, r->v, p->t_us) != RATTLE_OK)
                    ? 1u
                    : 0u;
        }
    }
    enp_counters(p);
    return p->errors;
}
