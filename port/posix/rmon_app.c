/* rattlemon application logic (see rmon_app.h): codec + E2E in, monitor, codec out. */
#include "rmon_app.h"

#include <stdio.h>
#include <string.h>

#include <linux/can/error.h>

/* The contract's input block: PinionSpeed 0x0C0, GearboxState 0x0C1, the rest of 0x0C0..0x0CF
 * is reserved (unknown). Frames outside the block are other nodes' traffic: the live socket's
 * kernel filter drops them, and so does rmon_app_on_frame (for replayed whole-bus logs). */
#define RMON_INPUT_BLOCK_ID   0x0C0u
#define RMON_INPUT_BLOCK_MASK 0x7F0u

void rmon_app_default_options(rmon_app_options_t *opt)
{
    opt->speed_timeout_ns = 50000000u;  /* 50 ms: ~16 PinionSpeed cycles */
    opt->state_timeout_ns = 500000000u; /* 500 ms: 5 GearboxState cycles */
}

int rmon_app_init(rmon_app_t *app, const rattle_conf_gearbox_t *conf, const rmon_app_options_t *opt,
                  char *err, size_t errlen)
{
    memset(app, 0, sizeof(*app));
    app->opt = *opt;
    if (conf->n_pairs == 0u || conf->n_pairs > RATTLE_CODEC_PAIRS) {
        snprintf(err, errlen, "%s: %u gear pairs (1 .. %u supported)", conf->path, conf->n_pairs,
                 RATTLE_CODEC_PAIRS);
        return -1;
    }
    app->n_pairs = (uint8_t)conf->n_pairs;
    for (uint8_t i = 0; i < app->n_pairs; i++) {
        snprintf(app->pair_name[i], sizeof(app->pair_name[i]), "%s", conf->pairs[i].name);
    }
    /* the ECU's path: the sealed calibration image, then the monitor from it */
    rattle_calib_t calib; /* read by rattle_monitor_init only */
    rattle_monitor_config_t mc;
    memset(&mc, 0, sizeof(mc));
    rattle_diag_t diag;
    memset(&diag, 0, sizeof(diag));
    rattle_err_t e = rattle_conf_to_calib(conf, &calib, &diag);
    if (e == RATTLE_OK) {
        mc.calib = &calib;
        e = rattle_monitor_init(&app->mon, &mc, app->pairs, app->n_pairs, &diag);
    }
    if (e != RATTLE_OK) {
        char buf[256];
        snprintf(err, errlen, "%s", rattle_conf_diag_str(conf, &diag, buf, sizeof(buf)));
        return -1;
    }
    e = rattle_codec_rx_init(&app->rx);
    if (e != RATTLE_OK) {
        snprintf(err, errlen, "codec receiver init: %s", rattle_err_str(e));
        return -1;
    }
    /* Frame cycle: RATTLE_CODEC_SPEED_SAMPLES samples at the sensor rate (3 ms at 1 kHz). */
    e = rattle_speed_seq_init(
        &app->seq, (uint32_t)(RATTLE_CODEC_SPEED_SAMPLES * 1000000u / calib.est.sample_rate_hz));
    if (e != RATTLE_OK) {
        snprintf(err, errlen, "PinionSpeed sequence tracker: %s", rattle_err_str(e));
        return -1;
    }
    app->gearbox.trans_state = RATTLE_CODEC_TRANS_INVALID;
    return 0;
}

static void count_reject(rmon_app_t *app, rattle_err_t e)
{
    switch (e) {
    case RATTLE_ERR_UNKNOWN_ID:
        app->c.rej_unknown_id++;
        break;
    case RATTLE_ERR_LENGTH:
        app->c.rej_length++;
        break;
    case RATTLE_ERR_CRC:
        app->c.rej_crc++;
        break;
    case RATTLE_ERR_SEQUENCE:
        app->c.rej_sequence++;
        break;
    default: /* BELOW_MIN / ABOVE_MAX and anything else the decoder refuses */
        app->c.rej_range++;
        break;
    }
}

/* Input went stale: count once, and make sure nothing derived from it stays valid. */
static void speed_goes_stale(rmon_app_t *app)
{
    app->speed_stale = true;
    app->c.stale_speed++;
    (void)rattle_monitor_gap(&app->mon, 1u); /* the sample stream is broken: re-settle */
}

static void state_goes_stale(rmon_app_t *app)
{
    app->state_stale = true;
    app->c.stale_state++;
    app->gearbox.oil_temp_valid = false;
    app->gearbox.oil_temp = 0;
    app->gearbox.trans_state = RATTLE_CODEC_TRANS_INVALID;
    (void)rattle_monitor_set_oil(&app->mon, 0, 0u);
    (void)rattle_monitor_set_state(&app->mon, RATTLE_TRANS_INVALID);
}

void rmon_app_check_stale(rmon_app_t *app, uint64_t t_ns)
{
    if (app->have_speed && !app->speed_stale && t_ns > app->t_speed_ns &&
        t_ns - app->t_speed_ns > app->opt.speed_timeout_ns) {
        speed_goes_stale(app);
    }
    if (app->have_state && !app->state_stale && t_ns > app->t_state_ns &&
        t_ns - app->t_state_ns > app->opt.state_timeout_ns) {
        state_goes_stale(app);
    }
}

void rmon_app_time_jump(rmon_app_t *app)
{
    app->c.time_jumps++;
    app->c.gaps++;
    rattle_speed_seq_reset(&app->seq);
    (void)rattle_codec_rx_init(&app->rx); /* GearboxState's E2E counter starts over too */
    app->prev_missing = false;
    if (app->have_speed && !app->speed_stale) {
        speed_goes_stale(app);
    } else {
        (void)rattle_monitor_gap(&app->mon, 1u);
    }
    if (app->have_state && !app->state_stale) {
        state_goes_stale(app);
    }
}

/* The 8-bit sequence of a CRC-checked PinionSpeed frame. Returns false if the frame must not
 * be used (repeated, or does not fit the elapsed time: counted as a sequence error). */
static bool speed_sequence(rmon_app_t *app, uint8_t seq, uint64_t t_ns)
{
    uint32_t lost = 0;
    /* (live receive times can step back a little: the realtime-monotonic offset is read once
     * per batch; only a real silence of 1000 s counts here) */
    if (app->seq.have && t_ns > app->t_seq_ns && t_ns - app->t_seq_ns > 1000000000000ull) {
        rattle_speed_seq_reset(&app->seq); /* beyond the us clock's range: cannot be counted */
        app->c.seq_resyncs++;
        app->c.gaps++;
        (void)rattle_monitor_gap(&app->mon, RATTLE_CODEC_SPEED_SAMPLES);
    }
    app->t_seq_ns = t_ns > app->t_seq_ns ? t_ns : app->t_seq_ns;
    switch (rattle_speed_seq_check(&app->seq, seq, (uint32_t)(t_ns / 1000u), &lost)) {
    case RATTLE_SPEED_SEQ_REPEATED:
    case RATTLE_SPEED_SEQ_WRONG:
        app->c.rej_sequence++;
        return false;
    case RATTLE_SPEED_SEQ_LOST: {
        app->c.lost_frames += lost;
        app->c.gaps++;
        app->prev_missing = false;
        uint64_t n = (uint64_t)lost * RATTLE_CODEC_SPEED_SAMPLES;
        (void)rattle_monitor_gap(&app->mon, n > UINT32_MAX ? UINT32_MAX : (uint32_t)n);
        return true;
    }
    case RATTLE_SPEED_SEQ_RESYNC:
        app->c.seq_resyncs++;
        app->c.gaps++;
        app->prev_missing = false;
        (void)rattle_monitor_gap(&app->mon, RATTLE_CODEC_SPEED_SAMPLES);
        return true;
    case RATTLE_SPEED_SEQ_FIRST:
    case RATTLE_SPEED_SEQ_OK:
    default:
        return true;
    }
}

static void use_speed(rmon_app_t *app, const rattle_codec_msg_t *m, uint64_t t_ns)
{
    const rattle_msg_pinion_speed_t *ps = &m->u.pinion_speed;
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        const bool missing = ps->speed[i] == RATTLE_SAMPLE_MISSING;
        if (missing) {
            app->c.missing_samples++;
            if (!app->prev_missing) {
                app->c.gaps++; /* a run of missing samples is one gap event */
            }
        }
        app->prev_missing = missing;
    }
    (void)rattle_monitor_push(&app->mon, ps->speed, RATTLE_CODEC_SPEED_SAMPLES);
    app->have_speed = true;
    app->speed_stale = false;
    app->t_speed_ns = t_ns;
    app->c.rx_speed++;
}

static void use_state(rmon_app_t *app, const rattle_codec_msg_t *m, uint64_t t_ns)
{
    const rattle_msg_gearbox_state_t *g = &m->u.gearbox_state;
    app->gearbox = *g;
    (void)rattle_monitor_set_oil(&app->mon, g->oil_temp, g->oil_temp_valid ? 1u : 0u);
    (void)rattle_monitor_set_state(&app->mon, g->trans_state);
    app->have_state = true;
    app->state_stale = false;
    app->t_state_ns = t_ns;
    app->c.rx_state++;
}

void rmon_app_on_frame(rmon_app_t *app, const rattle_can_frame_t *frame, uint64_t t_ns)
{
    if ((frame->id & RMON_INPUT_BLOCK_MASK) != RMON_INPUT_BLOCK_ID || frame->id > 0x7FFu) {
        app->c.rx_foreign++; /* not addressed to us (the live kernel filter drops these) */
        return;
    }
    app->c.rx_frames++;
    /* An input that was silent past its timeout is stale even if this frame revives it: the
     * gap is counted and the estimator re-settles before anything is valid again. */
    rmon_app_check_stale(app, t_ns);
    rattle_can_frame_t f = *frame;
    if (f.len > RATTLE_CAN_MAX_LEN) {
        app->c.rej_length++;
        return;
    }
    rattle_codec_msg_t m;
    /* PinionSpeed: CRC only here; its sequence is checked with all 8 bits and the receive time
     * (the 4-bit E2E counter cannot see 16 lost frames). */
    const bool speed = f.id == RATTLE_CAN_ID_PINION_SPEED;
    rattle_err_t e = rattle_codec_decode(speed ? NULL : &app->rx, &f, &m);
    if (e == RATTLE_OK && m.slot != RATTLE_CODEC_SLOT_PINION_SPEED &&
        m.slot != RATTLE_CODEC_SLOT_GEARBOX_STATE) {
        e = RATTLE_ERR_UNKNOWN_ID; /* defensive: the block holds no output of the contract */
    }
    if (e != RATTLE_OK) {
        count_reject(app, e);
        return;
    }
    if (speed && !speed_sequence(app, m.u.pinion_speed.seq, t_ns)) {
        return;
    }
    app->c.rx_used++;
    if (m.slot == RATTLE_CODEC_SLOT_PINION_SPEED) {
        use_speed(app, &m, t_ns);
    } else {
        use_state(app, &m, t_ns);
    }
}

void rmon_app_sync_counters(rmon_app_t *app)
{
    rattle_est_out_t eo;
    if (rattle_monitor_est(&app->mon, &eo) == RATTLE_OK) {
        app->c.speed_low = eo.counters.low;
        app->c.speed_high = eo.counters.high;
        app->c.speed_steps = eo.counters.step;
    }
}

void rmon_app_on_error_frame(rmon_app_t *app, uint32_t err_class)
{
    app->c.rx_frames++;
    app->c.err_frames++;
    bool known = false;
    if ((err_class & CAN_ERR_BUSOFF) != 0u) {
        app->c.err_busoff++;
        known = true;
    }
    if ((err_class & CAN_ERR_CRTL) != 0u) {
        app->c.err_ctrl++;
        known = true;
    }
    if ((err_class & CAN_ERR_RESTARTED) != 0u) {
        app->c.err_restarted++;
        known = true;
    }
    if (!known) {
        app->c.err_other++;
    }
}

/* Wire level of the RMS, dB re 1 um/s^2, Q16.16 (the codec's helper; rms = 0 gives the wire
 * floor 0 dB, "<= 1 um/s^2"). */
static rattle_q16_t rms_level_q16(const rattle_report_t *r)
{
    rattle_q16_t level = 0;
    (void)rattle_codec_rms_level(r->rms, RATTLE_UQ32_FRAC, &level);
    return level < 0 ? 0 : level;
}

static rattle_q16_t uq32_to_q16(rattle_uq32_t v)
{
    uint64_t q = (v + ((uint64_t)1 << 15)) >> 16;
    return q > (uint64_t)INT32_MAX ? INT32_MAX : (rattle_q16_t)q;
}

/* Report -> RattleStatus message; a field is valid only if the report says so and no input is
 * stale. */
static void status_of_report(const rmon_app_t *app, uint8_t i, const rattle_report_t *r,
                             rattle_msg_rattle_status_t *s)
{
    memset(s, 0, sizeof(*s));
    s->pair = i;
    if (app->speed_stale || app->state_stale || !app->have_speed || !app->have_state) {
        return; /* valid = 0: everything travels as not available */
    }
    uint8_t v = 0;
    if ((r->valid & RATTLE_REPORT_V_FLAG) != 0u && (r->valid & RATTLE_REPORT_V_CLASS) != 0u &&
        r->impact_class <= RATTLE_CODEC_IMPACT_DOUBLE) {
        v |= RATTLE_CODEC_RS_VALID_STATUS;
        s->rattle = r->rattle != 0u;
        s->impact_class = r->impact_class;
    }
    if ((r->valid & RATTLE_REPORT_V_RMS) != 0u) {
        v |= RATTLE_CODEC_RS_VALID_RMS;
        s->rms_level = rms_level_q16(r);
    }
    if ((r->valid & RATTLE_REPORT_V_INDEX) != 0u) {
        v |= RATTLE_CODEC_RS_VALID_INDEX;
        s->index = r->index > (uint32_t)INT32_MAX ? INT32_MAX : (rattle_q16_t)r->index;
    }
    if ((r->valid & RATTLE_REPORT_V_DB) != 0u) {
        v |= RATTLE_CODEC_RS_VALID_DB;
        s->level_db = r->level_db;
    }
    if ((r->valid & RATTLE_REPORT_V_VD) != 0u) {
        v |= RATTLE_CODEC_RS_VALID_VD;
        s->v_d = uq32_to_q16(r->v_d);
    }
    s->valid = v;
}

/* Saturation bit n of a RattleStatus encode -> validity bit it invalidates. */
static const uint8_t k_rs_sat_valid[4] = {RATTLE_CODEC_RS_VALID_RMS, RATTLE_CODEC_RS_VALID_INDEX,
                                          RATTLE_CODEC_RS_VALID_DB, RATTLE_CODEC_RS_VALID_VD};
static const uint8_t k_es_sat_valid[3] = {
    RATTLE_CODEC_ES_VALID_OMEGA_M, RATTLE_CODEC_ES_VALID_DELTA, RATTLE_CODEC_ES_VALID_QUALITY};

static uint8_t next_counter(rmon_app_t *app, rattle_codec_slot_t slot)
{
    uint8_t c = app->tx_counter[slot];
    app->tx_counter[slot] = (uint8_t)((c + 1u) % RATTLE_E2E_P2_COUNTER_MOD);
    return c;
}

/* Encode a RattleStatus; a saturated field is not representable, so it goes out as not
 * available (never a clamped number flagged valid). Returns 1 if a frame was produced. */
static unsigned encode_rs(rmon_app_t *app, rattle_msg_rattle_status_t *s, rattle_can_frame_t *f)
{
    uint8_t ctr =
        next_counter(app, (rattle_codec_slot_t)(RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + s->pair));
    uint32_t sat = 0;
    rattle_err_t e = rattle_codec_encode_rattle_status(s, ctr, f, &sat);
    if (e == RATTLE_ERR_OVERFLOW && sat != 0u) {
        for (unsigned b = 0; b < 4u; b++) {
            if ((sat & (1u << b)) != 0u) {
                s->valid = (uint8_t)(s->valid & ~k_rs_sat_valid[b]);
            }
        }
        e = rattle_codec_encode_rattle_status(s, ctr, f, &sat);
    }
    if (e != RATTLE_OK || f->len == 0u) {
        app->c.tx_errors++;
        return 0;
    }
    return 1;
}

static unsigned encode_es(rmon_app_t *app, rattle_msg_estimator_status_t *s, rattle_can_frame_t *f)
{
    uint8_t ctr = next_counter(app, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS);
    uint32_t sat = 0;
    rattle_err_t e = rattle_codec_encode_estimator_status(s, ctr, f, &sat);
    if (e == RATTLE_ERR_OVERFLOW && sat != 0u) {
        for (unsigned b = 0; b < 3u; b++) {
            if ((sat & (1u << b)) != 0u) {
                s->valid = (uint8_t)(s->valid & ~k_es_sat_valid[b]);
            }
        }
        e = rattle_codec_encode_estimator_status(s, ctr, f, &sat);
    }
    if (e != RATTLE_OK || f->len == 0u) {
        app->c.tx_errors++;
        return 0;
    }
    return 1;
}

unsigned rmon_app_tick(rmon_app_t *app, uint64_t t_ns, rattle_can_frame_t *out, rmon_status_t *st)
{
    rmon_app_check_stale(app, t_ns);
    app->c.ticks++;
    memset(st, 0, sizeof(*st));
    st->seq = app->c.ticks;
    st->t_ns = t_ns;
    st->speed_stale = app->speed_stale || !app->have_speed;
    st->state_stale = app->state_stale || !app->have_state;
    st->speed_seen = app->have_speed;
    st->state_seen = app->have_state;
    st->gearbox = app->gearbox;
    if (st->state_stale) {
        st->gearbox.oil_temp_valid = false;
        st->gearbox.oil_temp = 0;
        st->gearbox.trans_state = RATTLE_CODEC_TRANS_INVALID;
    }
    st->n_pairs = app->n_pairs;

    rattle_report_t rep[RATTLE_CODEC_PAIRS];
    (void)rattle_monitor_update(&app->mon, rep, app->n_pairs);
    rattle_est_out_t eo;
    (void)rattle_monitor_est(&app->mon, &eo);
    app->last_outputs = eo.counters.outputs;
    rmon_app_sync_counters(app);

    unsigned n = 0;
    rattle_msg_estimator_status_t es;
    memset(&es, 0, sizeof(es));
    es.state = eo.state <= RATTLE_CODEC_EST_UNEXPLAINED ? eo.state : RATTLE_CODEC_EST_UNEXPLAINED;
    es.periods = eo.periods > 255u ? 255u : (uint8_t)eo.periods;
    if (eo.state == RATTLE_EST_VALID && !st->speed_stale) {
        es.valid = RATTLE_CODEC_ES_VALID_ALL;
        es.omega_m = eo.omega_m;
        es.delta_omega = eo.delta_omega;
        es.quality = (rattle_q16_t)eo.quality; /* Q0.16 in [0, 1) is Q15.16 in [0, 1) */
    } else if (eo.state == RATTLE_EST_UNEXPLAINED && !st->speed_stale) {
        es.valid = RATTLE_CODEC_ES_VALID_QUALITY; /* the quality says why */
        es.quality = (rattle_q16_t)eo.quality;
    }
    if (encode_es(app, &es, &out[n]) != 0u) {
        (void)rattle_codec_decode_estimator_status(&out[n], &st->est, NULL);
        n++;
    }
    for (uint8_t i = 0; i < app->n_pairs; i++) {
        rattle_msg_rattle_status_t rs;
        status_of_report(app, i, &rep[i], &rs);
        if (encode_rs(app, &rs, &out[n]) != 0u) {
            (void)rattle_codec_decode_rattle_status(&out[n], &st->pairs[i], NULL);
            n++;
        } else {
            st->pairs[i].pair = i;
        }
    }
    app->last = *st;
    return n;
}

static uint32_t low32(uint64_t v)
{
    return (uint32_t)(v & 0xFFFFFFFFu);
}

unsigned rmon_app_diag(rmon_app_t *app, rattle_can_frame_t *out)
{
    rattle_msg_diagnostics_t d;
    d.rej_length = low32(app->c.rej_length);
    d.rej_unknown_id = low32(app->c.rej_unknown_id);
    d.rej_crc = low32(app->c.rej_crc);
    d.rej_sequence = low32(app->c.rej_sequence);
    d.rej_range = low32(app->c.rej_range);
    d.gaps = low32(app->c.gaps);
    d.stale = low32(app->c.stale_speed + app->c.stale_state);
    uint8_t ctr = next_counter(app, RATTLE_CODEC_SLOT_DIAGNOSTICS);
    if (rattle_codec_encode_diagnostics(&d, ctr, out, NULL) != RATTLE_OK || out->len == 0u) {
        app->c.tx_errors++;
        return 0;
    }
    return 1;
}

bool rmon_app_has_new_output(const rmon_app_t *app)
{
    rattle_est_out_t eo;
    (void)rattle_monitor_est(&app->mon, &eo);
    return eo.counters.outputs != app->last_outputs;
}
