/* The edge replay's text lines (see edge_report.h). No stdio: the target has none. */
#include "edge_report.h"

typedef struct out {
    char *buf;
    size_t n;
} out_t;

static void put_s(out_t *o, const char *s)
{
    while (*s != '\0' && o->n + 1u < EDGE_REPORT_LINE) {
        o->buf[o->n++] = *s++;
    }
    o->buf[o->n] = '\0';
}

static void put_u(out_t *o, uint32_t v)
{
    char d[11];
    unsigned k = 0;
    do {
        d[k++] = (char)('0' + (char)(v % 10u));
        v /= 10u;
    } while (v != 0u);
    char s[12];
    for (unsigned i = 0; i < k; i++) {
        s[i] = d[k - 1u - i];
    }
    s[k] = '\0';
    put_s(o, s);
}

static void put_i(out_t *o, int32_t v)
{
    if (v < 0) {
        put_s(o, "-");
        put_u(o, 0u - (uint32_t)v);
    } else {
        put_u(o, (uint32_t)v);
    }
}

static void put_x(out_t *o, uint32_t v)
{
    static const char hex[] = "0123456789abcdef";
    char s[11] = "0x";
    for (unsigned i = 0; i < 8u; i++) {
        s[2u + i] = hex[(v >> (28u - 4u * i)) & 0xFu];
    }
    s[10] = '\0';
    put_s(o, s);
}

static void put_kv(out_t *o, const char *k, uint32_t v)
{
    put_s(o, " ");
    put_s(o, k);
    put_s(o, " ");
    put_u(o, v);
}

static uint32_t fault_sum(const rattle_edge_counters_t *c)
{
    return c->duplicate + c->backwards + c->stopped + c->extra + c->lost + c->gap_missing + c->low +
           c->high + c->timeout;
}

void edge_report_init(edge_report_t *r)
{
    r->outputs = 0u;
    r->resets = 0u;
    r->faults = 0u;
}

size_t edge_report_pass(edge_report_t *r, const rattle_edge_t *e, uint32_t pass, char *buf)
{
    rattle_est_out_t o;
    rattle_edge_counters_t c;
    const rattle_err_t got = rattle_edge_get(e, &o);
    out_t w = {buf, 0u};
    buf[0] = '\0';
    if ((got != RATTLE_OK && got != RATTLE_ERR_NOT_READY) ||
        rattle_edge_counters(e, &c) != RATTLE_OK) {
        put_s(&w, "edge ");
        put_u(&w, pass);
        put_s(&w, " error ");
        put_i(&w, (int32_t)got);
        put_s(&w, "\n");
        return w.n;
    }
    const uint32_t faults = fault_sum(&c);
    if (c.outputs == r->outputs && c.resets == r->resets && faults == r->faults) {
        return 0u;
    }
    r->outputs = c.outputs;
    r->resets = c.resets;
    r->faults = faults;
    static const char *const names[] = {"SETTLING", "VALID", "GAP", "IMPLAUSIBLE", "UNEXPLAINED"};
    put_s(&w, "edge ");
    put_u(&w, pass);
    put_s(&w, " ");
    put_s(&w, (o.state < sizeof names / sizeof names[0]) ? names[o.state] : "?");
    put_s(&w, " w ");
    put_x(&w, (uint32_t)o.omega_m);
    put_s(&w, " dw ");
    put_x(&w, (uint32_t)o.delta_omega);
    put_kv(&w, "q", o.quality);
    put_kv(&w, "h", o.harmonics);
    put_kv(&w, "out", c.outputs);
    put_kv(&w, "rst", c.resets);
    put_kv(&w, "fault", c.last_fault);
    put_s(&w, "\n");
    return w.n;
}

size_t edge_report_end(const rattle_edge_t *e, char *buf)
{
    rattle_edge_counters_t c;
    out_t w = {buf, 0u};
    buf[0] = '\0';
    if (rattle_edge_counters(e, &c) != RATTLE_OK) {
        put_s(&w, "edge end error\n");
        return w.n;
    }
    put_s(&w, "edge end");
    put_kv(&w, "edges", c.edges);
    put_kv(&w, "duplicate", c.duplicate);
    put_kv(&w, "backwards", c.backwards);
    put_kv(&w, "stopped", c.stopped);
    put_kv(&w, "extra", c.extra);
    put_kv(&w, "lost", c.lost);
    put_kv(&w, "gap_missing", c.gap_missing);
    put_kv(&w, "low", c.low);
    put_kv(&w, "high", c.high);
    put_kv(&w, "timeout", c.timeout);
    put_kv(&w, "resets", c.resets);
    put_kv(&w, "syncs", c.syncs);
    put_kv(&w, "blocks", c.blocks);
    put_kv(&w, "outputs", c.outputs);
    put_kv(&w, "unexplained", c.unexplained);
    put_kv(&w, "learned", c.learned);
    put_kv(&w, "learn_frozen", c.learn_frozen);
    put_s(&w, "\nedge pitch");
    for (uint32_t k = 0u; k < e->teeth; k++) {
        put_s(&w, " ");
        put_i(&w, rattle_edge_pitch_error(e, k));
    }
    put_s(&w, "\n");
    return w.n;
}
