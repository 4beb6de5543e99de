/* rattle-analyze: updates.csv, speed.csv and the summary statistics (see ran_updates.h). */
#include "ran_updates.h"

#include <math.h>
#include <string.h>

#include "rattle/codec.h"
#include "rmon_out.h"

void ran_updates_init(ran_updates_t *u, FILE *upd, FILE *spd, const rmon_app_t *app,
                      unsigned rate_hz, uint64_t t0_ns)
{
    memset(u, 0, sizeof(*u));
    u->upd = upd;
    u->spd = spd;
    u->app = app;
    u->rate_hz = rate_hz;
    u->t0_ns = t0_ns;
    /* a unit suffix on every column with a unit (docs/analyze.md): _s, _rad_s, _mps2 */
    fputs("t_s,omega_m_rad_s,delta_omega_rad_s,quality,est_state,speed_input,state_input", upd);
    for (unsigned i = 0; i < app->n_pairs; i++) {
        const char *nm = app->pair_name[i];
        fprintf(upd, ",%s_impact_model,%s_rattle,%s_class,%s_rms_mps2,%s_index,%s_uncertain,%s_why",
                nm, nm, nm, nm, nm, nm, nm);
    }
    fputc('\n', upd);
    fputs("t,speed\n", spd);
}

static double secs(const ran_updates_t *u, uint64_t t_ns)
{
    return t_ns >= u->t0_ns ? (double)(t_ns - u->t0_ns) * 1e-9 : -(double)(u->t0_ns - t_ns) * 1e-9;
}

static void min_max(double v, uint64_t n_before, double *mn, double *mx)
{
    if (n_before == 0u || v < *mn) {
        *mn = v;
    }
    if (n_before == 0u || v > *mx) {
        *mx = v;
    }
}

/* ",flag" (0/1), or "," when not valid. */
static void flag(FILE *f, bool v, int valid)
{
    fputc(',', f);
    if (valid) {
        fputc(v ? '1' : '0', f);
    }
}

/* ",value" of a decoded wire value with its DBC decimals (RMON_DP_*), or "," when not valid. */
static void wire(FILE *f, int32_t v, unsigned dp, int valid)
{
    fputc(',', f);
    if (valid) {
        rmon_put_wire(f, v, dp);
    }
}

static void est_row(ran_updates_t *u, const rattle_msg_estimator_status_t *e)
{
    const int om_v = (e->valid & RATTLE_CODEC_ES_VALID_OMEGA_M) != 0u;
    const int dw_v = (e->valid & RATTLE_CODEC_ES_VALID_DELTA) != 0u;
    const int q_v = (e->valid & RATTLE_CODEC_ES_VALID_QUALITY) != 0u;
    const double om = (double)e->omega_m / 65536.0;
    const double dw = (double)e->delta_omega / 65536.0;
    const double q = (double)e->quality / 65536.0;
    wire(u->upd, e->omega_m, RMON_DP_SPEED, om_v);
    wire(u->upd, e->delta_omega, RMON_DP_SPEED, dw_v);
    wire(u->upd, e->quality, RMON_DP_QUALITY, q_v);
    fprintf(u->upd, ",%s", rmon_est_state_name(e->state));
    if (e->state < RAN_EST_STATES) {
        u->n_state[e->state]++;
    }
    if (om_v && dw_v) {
        min_max(om, u->n_est, &u->om_min, &u->om_max);
        min_max(dw, u->n_est, &u->dw_min, &u->dw_max);
        u->om_sum += om;
        u->dw_sum += dw;
        u->q_sum += q_v ? q : 0.0;
        u->n_est++;
    }
}

/* The reasons an update of a pair was not valid: the library's report status bits. */
static void count_reasons(const rattle_report_t *rep, const rattle_msg_gearbox_state_t *gs,
                          ran_pair_stats_t *s)
{
    s->n_invalid++;
    for (unsigned b = 0; b < RAN_REASONS; b++) {
        const uint32_t bit = (uint32_t)1u << b;
        if (bit != RATTLE_REPORT_S_SATURATED && bit != RATTLE_REPORT_S_NO_RATTLE &&
            (rep->status & bit) != 0u) {
            s->n_reason[b]++;
        }
    }
    if ((rep->status & RATTLE_REPORT_S_OIL) != 0u) {
        s->oil_c = gs->oil_temp_valid ? (double)gs->oil_temp / 65536.0 : (double)NAN;
    }
}

static void pair_row(ran_updates_t *u, const rmon_status_t *st, unsigned i)
{
    const rattle_msg_rattle_status_t *p = &st->pairs[i];
    ran_pair_stats_t *s = &u->pair[i];
    const int sv = (p->valid & RATTLE_CODEC_RS_VALID_STATUS) != 0u &&
                   p->impact_class <= RATTLE_CODEC_IMPACT_DOUBLE;
    const int rv = (p->valid & RATTLE_CODEC_RS_VALID_RMS) != 0u;
    const int iv = (p->valid & RATTLE_CODEC_RS_VALID_INDEX) != 0u;
    const double rms = rmon_rms_from_level(p->rms_level);
    const double idx = (double)p->index / 65536.0;
    fprintf(u->upd, ",%s", rattle_impact_model_name(u->app->node.pairs[i].coef.impact_model));
    flag(u->upd, p->rattle, sv);
    fprintf(u->upd, ",%s", sv ? rmon_class_name(p->impact_class) : "");
    fputc(',', u->upd);
    if (rv) {
        rmon_put_rms(u->upd, p->rms_level); /* RMON_RMS_DIGITS significant digits */
    }
    wire(u->upd, p->index, RMON_DP_INDEX, iv);
    const int uk = rmon_uncertain_known(p);
    const bool unmeasured = uk && st->harmonics_unmeasured;
    flag(u->upd, p->uncertain, uk);
    /* why it is flagged (rattle_codec_uncertain_reason()), and RAN_WHY_UNMEASURED when the input
     * did not measure the harmonics (then a 0 does not cover them); empty: checked, none */
    fputc(',', u->upd);
    if (uk && p->uncertain) {
        fprintf(u->upd, "%s%s", rattle_codec_uncertain_reason(p->uncertain_why),
                unmeasured ? "+" RAN_WHY_UNMEASURED : "");
    } else if (unmeasured) {
        fputs(RAN_WHY_UNMEASURED, u->upd);
    }
    if (sv) {
        s->n_status++;
        s->n_rattle += p->rattle ? 1u : 0u;
        s->n_class[p->impact_class]++;
    } else {
        count_reasons(&u->app->node.reports[i], &st->gearbox, s);
    }
    if (rv) {
        min_max(rms, s->n_rms, &s->rms_min, &s->rms_max);
        s->rms_sum += rms;
        s->n_rms++;
    }
    if (unmeasured) {
        s->n_unmeasured++;
    }
    if (uk && p->uncertain) {
        s->n_uncertain++;
        s->n_why[p->uncertain_why & (RATTLE_CODEC_WHY_IRREGULAR | RATTLE_CODEC_WHY_HARMONICS)]++;
    }
    if (iv) {
        s->index_sum += idx;
        s->n_index++;
    }
}

static void on_status(void *ctx, const rmon_status_t *st)
{
    ran_updates_t *u = ctx;
    fprintf(u->upd, "%.6f", secs(u, st->t_ns));
    u->n_stale += (st->speed_stale || st->state_stale) ? 1u : 0u;
    est_row(u, &st->est);
    fprintf(u->upd, ",%s,%s", rmon_input_name(rmon_input_of(st->speed_seen, st->speed_stale)),
            rmon_input_name(rmon_input_of(st->state_seen, st->state_stale)));
    for (unsigned i = 0; i < u->app->n_pairs; i++) {
        pair_row(u, st, i);
    }
    fputc('\n', u->upd);
    u->n++;
}

/* One row of speed.csv at t s (NAN: an empty field). */
static void speed_row(ran_updates_t *u, double t, double rad_s)
{
    fprintf(u->spd, "%.6f,", t);
    if (!isnan(rad_s)) {
        fprintf(u->spd, "%.2f", rad_s);
    }
    fputc('\n', u->spd);
    u->n_samples++;
}

/* A used PinionSpeed frame: its three samples at t - 2/fs, t - 1/fs, t (the frame goes out
 * with its newest sample). The library decoder gives the values the monitor received. */
static void on_used(void *ctx, const rattle_can_frame_t *f, uint64_t t_ns)
{
    ran_updates_t *u = ctx;
    rattle_msg_pinion_speed_t m;
    if (f->id != RATTLE_CAN_ID_PINION_SPEED ||
        rattle_codec_decode_pinion_speed(f, &m) != RATTLE_OK) {
        return;
    }
    const double t = secs(u, t_ns);
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        const double ts = t - (double)(RATTLE_CODEC_SPEED_SAMPLES - 1u - i) / (double)u->rate_hz;
        speed_row(u, ts,
                  m.speed[i] != RATTLE_SAMPLE_MISSING ? (double)m.speed[i] / 65536.0 : (double)NAN);
    }
}

void ran_updates_speed(ran_updates_t *u, uint64_t t_ns, double rad_s)
{
    speed_row(u, secs(u, t_ns), rad_s);
}

rmon_feed_sink_t ran_updates_sink(ran_updates_t *u)
{
    rmon_feed_sink_t s;
    memset(&s, 0, sizeof(s));
    s.ctx = u;
    s.status = on_status;
    s.used = on_used;
    return s;
}

/* The bit in lo .. hi - 1 counted most often (the lowest on a tie); RAN_REASONS if none. */
static unsigned most_frequent(const ran_pair_stats_t *p, unsigned lo, unsigned hi)
{
    unsigned best = RAN_REASONS;
    for (unsigned b = lo; b < hi; b++) {
        if (p->n_reason[b] > 0u && (best == RAN_REASONS || p->n_reason[b] > p->n_reason[best])) {
            best = b;
        }
    }
    return best;
}

static void reason_text(FILE *f, const ran_pair_stats_t *p, unsigned b)
{
    const char *name = "";
    const char *what = rmon_report_reason(b, &name);
    if (((uint32_t)1u << b) == RATTLE_REPORT_S_OIL && !isnan(p->oil_c)) {
        fprintf(f, "oil temperature %.1f degC outside the drag model's -20 .. 120 degC", p->oil_c);
    } else {
        fputs(what, f);
    }
    fprintf(f, " (%s) in %llu", name, (unsigned long long)p->n_reason[b]);
}

/* ": REASON (NAME) in N of M updates" for the most frequent reason. The library evaluates the
 * drag and the impact only with a valid estimate and transmission state (report.c), so a reason
 * of that evaluation (bits 2 ..) comes first; the most frequent of the two gates (bits 0, 1)
 * follows as "; REASON (NAME) in K", or alone when no update got further. Nothing when no
 * invalid update had a reason. */
static void invalid_reason(FILE *f, const ran_pair_stats_t *p)
{
    const unsigned eval = most_frequent(p, 2u, RAN_REASONS);
    const unsigned gate = most_frequent(p, 0u, 2u);
    if (eval == RAN_REASONS && gate == RAN_REASONS) {
        return;
    }
    fputs(": ", f);
    reason_text(f, p, eval != RAN_REASONS ? eval : gate);
    fprintf(f, " of %llu updates", (unsigned long long)p->n_invalid);
    if (eval != RAN_REASONS && gate != RAN_REASONS) {
        fputs("; ", f);
        reason_text(f, p, gate);
    }
}

void ran_pair_summary(FILE *f, const char *name, const char *model, const ran_pair_stats_t *p)
{
    fprintf(f, "pair %s (impact model %s): ", name, model);
    if (p->n_status == 0u) {
        fprintf(f, "no valid update");
        invalid_reason(f, p);
        fputc('\n', f);
        return;
    }
    fprintf(f, "rattle in %llu of %llu valid updates; class double %llu, single %llu, none %llu",
            (unsigned long long)p->n_rattle, (unsigned long long)p->n_status,
            (unsigned long long)p->n_class[RATTLE_CODEC_IMPACT_DOUBLE],
            (unsigned long long)p->n_class[RATTLE_CODEC_IMPACT_SINGLE],
            (unsigned long long)p->n_class[RATTLE_CODEC_IMPACT_NONE]);
    if (p->n_rms > 0u && p->n_index > 0u) {
        fprintf(f, "; RMS %.1f m/s^2 (%.1f .. %.1f), %.3f x ref (means over %llu updates)",
                p->rms_sum / (double)p->n_rms, p->rms_min, p->rms_max,
                p->index_sum / (double)p->n_index, (unsigned long long)p->n_rms);
    }
    if ((p->n_rms > 0u) && (p->n_uncertain == 0u)) {
        fprintf(f, "; uncertain in 0 of %llu updates with a valid RMS",
                (unsigned long long)p->n_rms);
    }
    for (uint8_t why = 0u; (p->n_rms > 0u) && (why < 4u); why++) {
        if (p->n_why[why] > 0u) {
            fprintf(f, "; %s in %llu of %llu updates with a valid RMS",
                    rattle_codec_uncertain_text(why), (unsigned long long)p->n_why[why],
                    (unsigned long long)p->n_rms);
        }
    }
    if (p->n_unmeasured > 0u) {
        fprintf(f,
                "; " RAN_UNMEASURED_TEXT " in %llu of %llu updates with a valid RMS: the "
                "uncertain count does not cover them",
                (unsigned long long)p->n_unmeasured, (unsigned long long)p->n_rms);
    }
    fputc('\n', f);
}
