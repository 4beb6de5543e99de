/* rattlemon output formatting (see rmon_out.h). Host code: double is used for printing only. */
#include "rmon_out.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#include <time.h>

#define C(field, what)                                                                             \
    {                                                                                              \
#field, offsetof(rmon_counters_t, field), what                                             \
    }
static const rmon_counter_desc_t k_counters[] = {
    C(rx_frames, "frames read: data and error frames (malformed log lines: malformed_lines)"),
    C(rx_used, "frames used (passed every check)"),
    C(rx_speed, "PinionSpeed frames used"),
    C(rx_state, "GearboxState frames used"),
    C(rx_foreign, "frames outside the input block 0x0C0..0x0CF (ignored)"),
    C(rej_length, "rejected: wrong length"),
    C(rej_unknown_id, "rejected: ID not an input of the bus contract"),
    C(rej_crc, "rejected: E2E CRC error"),
    C(rej_sequence, "rejected: E2E counter repeated or out of sequence"),
    C(rej_range, "rejected: signal outside its DBC range"),
    C(lost_frames, "PinionSpeed frames lost (8-bit sequence against receive time)"),
    C(seq_resyncs, "PinionSpeed stream restarts (frames lost there unknown)"),
    C(gaps, "gap events: lost frames, resyncs, time jumps, runs of missing samples"),
    C(missing_samples, "speed samples marked missing (0xFFFF)"),
    C(speed_low, "speed samples refused by the estimator: below speed_min"),
    C(speed_high, "speed samples refused by the estimator: above speed_max"),
    C(speed_steps, "speed samples refused by the estimator: step > speed_step_max"),
    C(stale_speed, "PinionSpeed timeouts"),
    C(stale_state, "GearboxState timeouts"),
    C(err_frames, "error frames received"),
    C(err_busoff, "error frames: bus off"),
    C(err_ctrl, "error frames: controller problem"),
    C(err_restarted, "error frames: controller restarted"),
    C(err_other, "error frames: other classes"),
    C(kernel_drops, "frames dropped by the kernel on our queue (SO_RXQ_OVFL)"),
    C(link_down, "interface went down (ENETDOWN)"),
    C(link_gone, "interface removed (ENODEV)"),
    C(reopened, "socket re-created after the interface came back"),
    C(tx_frames, "status frames sent"),
    C(tx_errors, "status frames not sent (queue full, link down)"),
    C(ticks, "status updates"),
    C(tick_overruns, "status cycles missed"),
    C(late_updates, "status updates published more than one cycle late"),
    C(malformed_lines, "replay: log lines that are not a frame"),
    C(time_jumps, "replay: log time jumps (> 10 s forward, > 1 s back)"),
};
#undef C

const rmon_counter_desc_t *rmon_counter_table(size_t *n)
{
    *n = sizeof(k_counters) / sizeof(k_counters[0]);
    return k_counters;
}

uint64_t rmon_counter_value(const rmon_counters_t *c, const rmon_counter_desc_t *d)
{
    uint64_t v;
    memcpy(&v, (const unsigned char *)c + d->offset, sizeof(v));
    return v;
}

const char *rmon_class_name(uint8_t impact_class)
{
    switch (impact_class) {
    case RATTLE_CODEC_IMPACT_NONE:
        return "none";
    case RATTLE_CODEC_IMPACT_SINGLE:
        return "single";
    case RATTLE_CODEC_IMPACT_DOUBLE:
        return "double";
    default:
        return "n/a";
    }
}

const char *rmon_est_state_name(uint8_t state)
{
    switch (state) {
    case RATTLE_CODEC_EST_SETTLING:
        return "settling";
    case RATTLE_CODEC_EST_VALID:
        return "valid";
    case RATTLE_CODEC_EST_GAP:
        return "gap";
    case RATTLE_CODEC_EST_IMPLAUSIBLE:
        return "implausible";
    case RATTLE_CODEC_EST_UNEXPLAINED:
        return "unexplained";
    default:
        return "?";
    }
}

const char *rmon_trans_name(uint8_t trans)
{
    switch (trans) {
    case RATTLE_CODEC_TRANS_NEUTRAL:
        return "neutral";
    case RATTLE_CODEC_TRANS_IN_GEAR:
        return "in_gear";
    case RATTLE_CODEC_TRANS_SHIFTING:
        return "shifting";
    default:
        return "invalid";
    }
}

double rmon_rms_from_level(int32_t level_q16)
{
    return 1e-6 * pow(10.0, ((double)level_q16 / 65536.0) / 20.0);
}

void rmon_put_wire(FILE *f, int32_t v, unsigned dp)
{
    fprintf(f, "%.*f", (int)dp, (double)v / 65536.0);
}

void rmon_put_rms(FILE *f, int32_t level_q16)
{
    const double x = rmon_rms_from_level(level_q16);
    int dp = RMON_RMS_DIGITS - 1 - (int)floor(log10(x));
    if (nearbyint(x * pow(10.0, (double)dp)) >= pow(10.0, (double)RMON_RMS_DIGITS)) {
        dp--; /* rounds up to the next power of ten: 999.96 -> 1000, not 1000.0 */
    }
    fprintf(f, "%.*f", dp > 0 ? dp : 0, x);
}

rmon_input_t rmon_input_of(bool seen, bool stale)
{
    if (!seen) {
        return RMON_INPUT_NEVER;
    }
    return stale ? RMON_INPUT_STALE : RMON_INPUT_FRESH;
}

const char *rmon_input_name(rmon_input_t in)
{
    static const char *const k_names[] = {"fresh", "stale", "never_received"};
    return k_names[(unsigned)in <= (unsigned)RMON_INPUT_NEVER ? (unsigned)in : 2u];
}

/* A decoded wire value with its DBC decimals (RMON_DP_*), or null. */
static void q16(FILE *f, const char *key, int32_t v, unsigned dp, int valid)
{
    if (valid) {
        fprintf(f, "\"%s\":", key);
        rmon_put_wire(f, v, dp);
    } else {
        fprintf(f, "\"%s\":null", key);
    }
}

static const char *tf(int b)
{
    return b ? "true" : "false";
}

int rmon_uncertain_known(const rattle_msg_rattle_status_t *p)
{
    return (p->valid & RATTLE_CODEC_RS_VALID_STATUS) != 0u &&
           (p->valid & RATTLE_CODEC_RS_VALID_RMS) != 0u;
}

const char *rmon_uncertain_sep(const rattle_msg_rattle_status_t *p)
{
    return (rmon_uncertain_known(p) && p->uncertain) ? " " : "";
}

const char *rmon_uncertain_note(const rattle_msg_rattle_status_t *p)
{
    return (rmon_uncertain_known(p) && p->uncertain) ? rattle_codec_uncertain_text(p->uncertain_why)
                                                     : "";
}

void rmon_json_wire(FILE *f, const rattle_msg_estimator_status_t *e,
                    const rattle_msg_rattle_status_t *pairs, unsigned n_pairs,
                    const char (*names)[RATTLE_CONF_NAME_LEN])
{
    fprintf(f, "\"est\":{\"state\":\"%s\",\"valid\":%u,", rmon_est_state_name(e->state),
            (unsigned)e->valid);
    q16(f, "omega_m", e->omega_m, RMON_DP_SPEED, (e->valid & RATTLE_CODEC_ES_VALID_OMEGA_M) != 0u);
    fputc(',', f);
    q16(f, "delta_omega", e->delta_omega, RMON_DP_SPEED,
        (e->valid & RATTLE_CODEC_ES_VALID_DELTA) != 0u);
    fputc(',', f);
    q16(f, "quality", e->quality, RMON_DP_QUALITY,
        (e->valid & RATTLE_CODEC_ES_VALID_QUALITY) != 0u);
    fprintf(f, ",\"periods\":%u},\"pairs\":[", (unsigned)e->periods);
    for (unsigned i = 0; i < n_pairs; i++) {
        const rattle_msg_rattle_status_t *p = &pairs[i];
        int sv = (p->valid & RATTLE_CODEC_RS_VALID_STATUS) != 0u;
        int rv = (p->valid & RATTLE_CODEC_RS_VALID_RMS) != 0u;
        fprintf(f, "%s{\"pair\":%u,\"name\":\"%s\",\"valid\":%u,", i ? "," : "", (unsigned)p->pair,
                names[i], (unsigned)p->valid);
        if (sv) {
            fprintf(f, "\"rattle\":%s,\"class\":\"%s\",", tf(p->rattle),
                    rmon_class_name(p->impact_class));
        } else {
            fprintf(f, "\"rattle\":null,\"class\":null,");
        }
        q16(f, "rms_level", p->rms_level, RMON_DP_RMS_LEVEL, rv);
        if (rv) {
            fputs(",\"rms\":", f);
            rmon_put_rms(f, p->rms_level);
            fputc(',', f);
        } else {
            fprintf(f, ",\"rms\":null,");
        }
        q16(f, "index", p->index, RMON_DP_INDEX, (p->valid & RATTLE_CODEC_RS_VALID_INDEX) != 0u);
        fputc(',', f);
        q16(f, "level_db", p->level_db, RMON_DP_LEVEL_DB,
            (p->valid & RATTLE_CODEC_RS_VALID_DB) != 0u);
        fputc(',', f);
        q16(f, "v_d", p->v_d, RMON_DP_VD, (p->valid & RATTLE_CODEC_RS_VALID_VD) != 0u);
        if (rmon_uncertain_known(p)) {
            fprintf(f, ",\"uncertain\":%s", tf(p->uncertain));
        } else {
            fputs(",\"uncertain\":null", f);
        }
        /* why (rattle_codec_uncertain_reason()), null unless flagged */
        if (rmon_uncertain_known(p) && p->uncertain) {
            fprintf(f, ",\"reason\":\"%s\"}", rattle_codec_uncertain_reason(p->uncertain_why));
        } else {
            fputs(",\"reason\":null}", f);
        }
    }
    fputs("]", f);
}

void rmon_json_status(FILE *f, const rmon_status_t *st, const rmon_app_t *app)
{
    const rattle_msg_gearbox_state_t *g = &st->gearbox;
    fprintf(f, "{\"type\":\"status\",\"seq\":%llu,\"t\":%.6f,", (unsigned long long)st->seq,
            (double)st->t_ns * 1e-9);
    fprintf(f, "\"stale\":{\"speed\":%s,\"state\":%s},", tf(st->speed_stale), tf(st->state_stale));
    /* why an input is not fresh: stale (timed out) or never received (the bus cannot say) */
    fprintf(f, "\"input\":{\"speed\":\"%s\",\"state\":\"%s\"},",
            rmon_input_name(rmon_input_of(st->speed_seen, st->speed_stale)),
            rmon_input_name(rmon_input_of(st->state_seen, st->state_stale)));
    fprintf(f, "\"gearbox\":{");
    q16(f, "oil_temp", g->oil_temp, RMON_DP_OIL, g->oil_temp_valid);
    fprintf(f, ",\"trans_state\":\"%s\",\"clutch\":%s,\"idle\":%s},",
            rmon_trans_name(g->trans_state), tf(g->clutch_engaged), tf(g->idle));
    rmon_json_wire(f, &st->est, st->pairs, st->n_pairs, app->pair_name);
    fputs(",\"impact_model\":[", f); /* per pair, in the order of "pairs" */
    for (unsigned i = 0; i < st->n_pairs; i++) {
        fprintf(f, "%s\"%s\"", i ? "," : "",
                rattle_impact_model_name(app->node.pairs[i].coef.impact_model));
    }
    fputc(']', f);
    fputs("}\n", f);
}

void rmon_json_summary(FILE *f, const rmon_counters_t *c, const rmon_usage_t *use)
{
    size_t n;
    const rmon_counter_desc_t *t = rmon_counter_table(&n);
    fputs("{\"type\":\"summary\",\"counters\":{", f);
    for (size_t i = 0; i < n; i++) {
        fprintf(f, "%s\"%s\":%llu", i ? "," : "", t[i].name,
                (unsigned long long)rmon_counter_value(c, &t[i]));
    }
    fputc('}', f);
    if (use != NULL) {
        fprintf(f, ",\"usage\":{\"wall_s\":%.3f,\"cpu_user_s\":%.3f,\"cpu_sys_s\":%.3f}",
                use->wall_s, use->cpu_user_s, use->cpu_sys_s);
    }
    fputs("}\n", f);
}

void rmon_text_summary(FILE *f, const rmon_counters_t *c, const rmon_usage_t *use)
{
    size_t n;
    const rmon_counter_desc_t *t = rmon_counter_table(&n);
    fputs("rattlemon: counters\n", f);
    for (size_t i = 0; i < n; i++) {
        fprintf(f, "  %-16s %12llu  %s\n", t[i].name,
                (unsigned long long)rmon_counter_value(c, &t[i]), t[i].what);
    }
    if (use == NULL) {
        return;
    }
    fprintf(f, "  %.3f s elapsed, CPU %.3f s user + %.3f s system", use->wall_s, use->cpu_user_s,
            use->cpu_sys_s);
    if (use->wall_s >= RMON_USAGE_MIN_WALL_S) {
        const double cpu = use->cpu_user_s + use->cpu_sys_s;
        fprintf(f, " = %.2f %% of one core\n", 100.0 * cpu / use->wall_s);
    } else {
        fprintf(f, " (no CPU share: under %.1f s elapsed, too short to mean anything)\n",
                RMON_USAGE_MIN_WALL_S);
    }
}

const char *rmon_report_reason(unsigned b, const char **name)
{
    /* name and meaning of status bit b, from rattle/advanced/report.h */
    static const char *const k_reason[RMON_REPORT_REASONS][2] = {
        {"RATTLE_REPORT_S_EST_NOT_VALID", "the estimator not in state valid"},
        {"RATTLE_REPORT_S_STATE", "transmission state shifting, invalid or not received"},
        {"RATTLE_REPORT_S_OIL", "oil temperature invalid or not received"},
        {"RATTLE_REPORT_S_SPEED_RANGE", "wheel speed outside the drag model's envelope"},
        {"RATTLE_REPORT_S_DRAG_ERR", "drag evaluation failed"},
        {"RATTLE_REPORT_S_IMPACT_ERR", "impact solver failed"},
        {"", ""}, /* SATURATED: not a reason */
        {"", ""}, /* NO_RATTLE: not a reason */
        {"RATTLE_REPORT_S_COEF", "pair coefficients missing or corrupt"},
    };
    const unsigned k = b < RMON_REPORT_REASONS ? b : 6u;
    *name = k_reason[k][0];
    return k_reason[k][1];
}

unsigned rmon_report_reason_bit(uint32_t s)
{
    for (unsigned b = 2u; b < RMON_REPORT_REASONS + 2u; b++) {
        const unsigned k = b % RMON_REPORT_REASONS; /* 2 .. 8, then the gates 0, 1 */
        const uint32_t bit = (uint32_t)1u << k;
        if (bit != RATTLE_REPORT_S_SATURATED && bit != RATTLE_REPORT_S_NO_RATTLE &&
            (s & bit) != 0u) {
            return k;
        }
    }
    return RMON_REPORT_REASONS;
}

/* "status invalid: REASON" of pair i for --text. */
static void text_invalid(FILE *f, const rmon_status_t *st, const rmon_app_t *app, unsigned i)
{
    const unsigned b = rmon_report_reason_bit(app->node.reports[i].status);
    const char *name = "";
    if (st->speed_stale || st->state_stale) {
        const bool spd = st->speed_stale;
        const bool seen = spd ? st->speed_seen : st->state_seen;
        if (seen) {
            fprintf(f, "status invalid: %s input stale\n", spd ? "speed" : "state");
        } else {
            fprintf(f, "status invalid: %s input never received (no %s frame yet)\n",
                    spd ? "speed" : "state", spd ? "PinionSpeed" : "GearboxState");
        }
    } else if (b < RMON_REPORT_REASONS) {
        const char *what = rmon_report_reason(b, &name);
        fprintf(f, "status invalid: %s (%s)\n", what, name);
    } else {
        fputs("status invalid: no reason in the pair's report\n", f);
    }
}

/* " [speed stale]", " [state never received]", ...: an input that is not fresh; "" if fresh. */
static const char *input_tag(rmon_input_t in, bool speed)
{
    static const char *const k_tags[2][2] = {{" [state stale]", " [state never received]"},
                                             {" [speed stale]", " [speed never received]"}};
    if (in == RMON_INPUT_FRESH) {
        return "";
    }
    return k_tags[speed ? 1 : 0][in == RMON_INPUT_NEVER ? 1 : 0];
}

void rmon_text_status(FILE *f, const rmon_status_t *st, const rmon_app_t *app)
{
    const rattle_msg_estimator_status_t *e = &st->est;
    fprintf(f, "t=%9.3f s est=%-11s", (double)st->t_ns * 1e-9, rmon_est_state_name(e->state));
    if ((e->valid & RATTLE_CODEC_ES_VALID_OMEGA_M) != 0u) {
        fprintf(f, " w_m=%7.2f", (double)e->omega_m / 65536.0);
    } else {
        fprintf(f, " w_m=    ---");
    }
    if ((e->valid & RATTLE_CODEC_ES_VALID_DELTA) != 0u) {
        fprintf(f, " dw=%6.2f rad/s", (double)e->delta_omega / 65536.0);
    } else {
        fprintf(f, " dw=   --- rad/s");
    }
    fprintf(f, "%s%s\n", input_tag(rmon_input_of(st->speed_seen, st->speed_stale), true),
            input_tag(rmon_input_of(st->state_seen, st->state_stale), false));
    for (unsigned i = 0; i < st->n_pairs; i++) {
        const rattle_msg_rattle_status_t *p = &st->pairs[i];
        fprintf(f, "  pair %u %-12s ", (unsigned)p->pair, app->pair_name[i]);
        if ((p->valid & RATTLE_CODEC_RS_VALID_STATUS) == 0u) {
            text_invalid(f, st, app, i);
            continue;
        }
        fprintf(f, "rattle=%-3s class=%-6s", p->rattle ? "yes" : "no",
                rmon_class_name(p->impact_class));
        /* at the wire's resolution, as --json (RMON_RMS_DIGITS, RMON_DP_INDEX) */
        fputs(" RMS=", f);
        if ((p->valid & RATTLE_CODEC_RS_VALID_RMS) != 0u) {
            rmon_put_rms(f, p->rms_level);
        } else {
            fputs("---", f);
        }
        fputs(" m/s^2", f);
        if ((p->valid & RATTLE_CODEC_RS_VALID_INDEX) != 0u) {
            fputs(" index=", f);
            rmon_put_wire(f, p->index, RMON_DP_INDEX);
            fputs(" x ref", f);
        }
        if ((p->valid & RATTLE_CODEC_RS_VALID_DB) != 0u) {
            fprintf(f, " level=%+7.1f dB", (double)p->level_db / 65536.0);
        }
        fprintf(f, " model=%s%s%s\n",
                rattle_impact_model_name(app->node.pairs[i].coef.impact_model),
                rmon_uncertain_sep(p), rmon_uncertain_note(p));
    }
}

/* Why an estimate that was valid is not now, by the estimator state (docs/estimator.md). */
static const char *est_lost_reason(uint8_t state)
{
    switch (state) {
    case RATTLE_CODEC_EST_SETTLING:
        return "settling again after a restart";
    case RATTLE_CODEC_EST_GAP:
        return "speed samples missing, settling again";
    case RATTLE_CODEC_EST_IMPLAUSIBLE:
        return "implausible speed samples, settling again";
    case RATTLE_CODEC_EST_UNEXPLAINED:
        return "window quality below the gate";
    default:
        return "held invalid while an input is stale"; /* state valid, bits cleared */
    }
}

unsigned rmon_readout(FILE *f, const rmon_status_t *st, const rmon_app_t *app, bool clear_eol)
{
    const char *eol = clear_eol ? "\033[K\n" : "\n";
    const rattle_msg_estimator_status_t *e = &st->est;
    time_t t = (time_t)(st->t_ns / 1000000000u);
    struct tm tm;
    char hms[16];
    gmtime_r(&t, &tm);
    strftime(hms, sizeof(hms), "%H:%M:%S", &tm);
    fprintf(f, "%s  #%-5llu estimator %-11s", hms, (unsigned long long)st->seq,
            rmon_est_state_name(e->state));
    if ((e->valid & RATTLE_CODEC_ES_VALID_ALL) == RATTLE_CODEC_ES_VALID_ALL) {
        fprintf(f, " w_m %6.2f rad/s  dw %5.2f rad/s  q %.2f", (double)e->omega_m / 65536.0,
                (double)e->delta_omega / 65536.0, (double)e->quality / 65536.0);
    } else if (!st->est_was_valid) {
        fputs(" (no valid estimate yet)", f);
    } else {
        fprintf(f, " (estimate lost: %s)", est_lost_reason(e->state));
    }
    if (!st->speed_seen || !st->state_seen) {
        fprintf(f, "  [waiting for input: %s never received]",
                !st->speed_seen ? (!st->state_seen ? "PinionSpeed and GearboxState" : "PinionSpeed")
                                : "GearboxState");
    } else if (st->speed_stale || st->state_stale) {
        fputs(st->speed_stale ? "  [speed input stale]" : "  [state input stale]", f);
    }
    fputs(eol, f);
    for (unsigned i = 0; i < st->n_pairs; i++) {
        const rattle_msg_rattle_status_t *p = &st->pairs[i];
        fprintf(f, "  %u %-14s", (unsigned)p->pair, app->pair_name[i]);
        if ((p->valid & RATTLE_CODEC_RS_VALID_STATUS) == 0u) {
            fprintf(f, "severity  ---        class ---     RMS      ---      m/s^2%s", eol);
            continue;
        }
        if ((p->valid & RATTLE_CODEC_RS_VALID_INDEX) != 0u) {
            fprintf(f, "severity %6.2f x ref", (double)p->index / 65536.0);
        } else {
            fputs("severity    ---      ", f);
        }
        if ((p->valid & RATTLE_CODEC_RS_VALID_DB) != 0u) {
            fprintf(f, " %+6.1f dB", (double)p->level_db / 65536.0);
        } else {
            fputs("    --- dB", f);
        }
        fprintf(f, "  class %-6s", p->rattle ? rmon_class_name(p->impact_class) : "none");
        if ((p->valid & RATTLE_CODEC_RS_VALID_RMS) != 0u) {
            fprintf(f, "  RMS %9.1f m/s^2", rmon_rms_from_level(p->rms_level));
        } else {
            fputs("  RMS       --- m/s^2", f);
        }
        fprintf(f, "  (%s model)%s%s%s",
                rattle_impact_model_name(app->node.pairs[i].coef.impact_model),
                rmon_uncertain_sep(p), rmon_uncertain_note(p), eol);
    }
    return 1u + st->n_pairs;
}
