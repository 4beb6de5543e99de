/* rattle edge input: mean speed omega_m and the firing-order amplitude delta_omega from the
 * timestamps of the edges of a toothed wheel (a timer-capture channel), as a transmission ECU
 * measures speed. docs/tooth-wheel.md gives the method, the derivation and the figures.
 *
 * Per edge (the hot path, rattle_edge_push()): the interval to the previous edge is checked
 * (duplicate, backwards, timer stopped, too fast / too slow, an extra edge, a lost edge, the
 * reference gap where it belongs) and the edge time is stored at its angle position in a block of
 * two revolutions (the missing teeth of the gap filled by least squares over the block's present
 * edges). Per block (two revolutions = whole engine cycles for 2- and 4-strokes): the time-domain
 * Fourier coefficient of omega(t) at the firing order over the block, computed exactly from the
 * edge times in the angle domain
 *   (1/T) integral omega(t) e^{-i Omega t} dt = (1/T) integral e^{-i Omega t(theta)} dtheta,
 * by the trapezoid rule on the tooth grid (spectrally accurate, no angle -> time correction left),
 * omega_m = block angle / block time (the exact time mean). Blocks are averaged into windows with
 * the same states, quality and output (rattle_est_out_t) as the time-domain estimator.
 * Tooth pitch errors are learned on line (rattle_edge_learn()).
 *
 * Fixed point only, no heap, no static state: the caller owns rattle_edge_t. One writer per
 * object; distinct objects are independent. */
#ifndef RATTLE_EDGE_H
#define RATTLE_EDGE_H

#include <stdint.h>

#include "rattle/error.h"
#include "rattle/advanced/estimator.h"
#include "rattle/advanced/fix.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_EDGE_CLOCK_MIN 1000000u  /* lowest timer clock, Hz */
#define RATTLE_EDGE_CLOCK_MAX 80000000u /* highest timer clock, Hz */
#define RATTLE_EDGE_TEETH_MIN 8u        /* fewest tooth positions per revolution */
#define RATTLE_EDGE_TEETH_MAX 200u      /* most tooth positions per revolution */
#define RATTLE_EDGE_GAP_MAX   2u        /* most missing teeth in the reference gap (60-2) */
/* Tooth positions per block (two revolutions), most. */
#define RATTLE_EDGE_BLOCK_MAX (2u * RATTLE_EDGE_TEETH_MAX)
/* Fewest tooth positions per excitation period (teeth >= 4 n_o). */
#define RATTLE_EDGE_MIN_TEETH_PER_PERIOD 4u
/* Fewest timer counts per tooth pitch at speed_max (the interval checks need a resolution). */
#define RATTLE_EDGE_MIN_COUNTS 32u
/* Blocks of history behind a block's residual (its third difference), as the estimator. */
#define RATTLE_EDGE_HIST 4u
/* Largest block amplitude |Z| / omega_m at which pitch learning runs, Q0.16 (2 %): learning
 * assumes no firing-order excitation (docs/tooth-wheel.md, why). */
#define RATTLE_EDGE_LEARN_DW_MAX 1311u
/* Most block harmonics in the gap fill's model (docs/tooth-wheel.md, reference gap): every
 * engine order up to the firing order (block harmonics 1 .. P, P <= 32) and the firing order's
 * 2nd and 3rd harmonic. */
#define RATTLE_EDGE_FILL_MAX 34u
/* Blocks per fit of the gap model's phasors (docs/tooth-wheel.md, reference gap): the harmonics'
 * sums are taken over every RATTLE_EDGE_FIT_BLOCKS-th block after a (re)start only, the blocks
 * between use that block's phasors relative to its mean (the model stays valid as omega_m moves);
 * the fill's least squares runs every block. */
#define RATTLE_EDGE_FIT_BLOCKS 4u
/* Blocks from the start of one measured block of the harmonics ratio to the next
 * (docs/tooth-wheel.md, harmonics): block settle_blocks + 2 after a (re)start is measured (its
 * result is ready for the first window), then every
 * RATTLE_EDGE_HARM_BLOCKS-th (32 revolutions), its orders 2 n_o and 3 n_o in one pass over its
 * positions. */
#define RATTLE_EDGE_HARM_BLOCKS 16u
/* Fewest teeth per revolution at which the harmonics ratio is measured (docs/tooth-wheel.md,
 * harmonics): on coarser wheels the position errors' and the gap fill's share of the bins 2 P,
 * 3 P is not held below RATTLE_REPORT_HARMONICS_MAX, learned or not: UNMEASURED there. */
#define RATTLE_EDGE_HARM_TEETH_MIN 36u
/* Largest learned correction, pitch Q1.15 (half a pitch: a runout of 1 % on 200 teeth is 0.32). */
#define RATTLE_EDGE_LEARN_MAX 16383

/* Configuration of an edge input. */
typedef struct rattle_edge_config {
    uint32_t clock_hz;      /* timer clock, Hz: 1e6 .. 8e7 (RATTLE_FIELD_EDGE_CLOCK) */
    uint8_t teeth;          /* tooth positions per revolution, missing ones included: 8 .. 200,
                               and >= 4 n_o (RATTLE_FIELD_EDGE_TEETH) */
    uint8_t gap;            /* missing teeth in the reference gap: 0 (none), 1, 2; at most
                               teeth / 8 (RATTLE_FIELD_EDGE_GAP) */
    uint8_t cylinders;      /* 1 .. 16 (RATTLE_FIELD_CYLINDERS) */
    uint8_t strokes;        /* 2 or 4; n_o = 2 cylinders / strokes (RATTLE_FIELD_STROKES) */
    rattle_q16_t speed_min; /* lowest plausible speed, rad/s Q15.16: 1 .. speed_max - 1 LSB
                               (RATTLE_FIELD_SPEED_MIN) */
    rattle_q16_t speed_max; /* highest plausible speed, rad/s Q15.16: .. 1000, and a pitch of
                               >= 32 timer counts at it (RATTLE_FIELD_SPEED_MAX) */
    uint8_t win_blocks;     /* blocks (2 revolutions each) per output window: 1 .. 16
                               (RATTLE_FIELD_AVERAGING) */
    uint8_t settle_blocks;  /* blocks after a (re)start before the first window: 3 .. 16
                               (RATTLE_FIELD_SETTLE) */
    uint8_t learn_shift;    /* pitch learning gain 2^-learn_shift per block: 0 (no learning)
                               or 1 .. 10 (RATTLE_FIELD_EDGE_LEARN) */
    uint8_t pad;
} rattle_edge_config_t;

/* Why the last reset happened (rattle_edge_counters_t.last_fault). */
typedef enum rattle_edge_fault {
    RATTLE_EDGE_FAULT_NONE = 0,        /* no fault since init */
    RATTLE_EDGE_FAULT_DUPLICATE = 1,   /* an edge with the previous edge's timestamp */
    RATTLE_EDGE_FAULT_BACKWARDS = 2,   /* a timestamp before the previous one */
    RATTLE_EDGE_FAULT_STOPPED = 3,     /* two or more edges with one timestamp: timer stopped */
    RATTLE_EDGE_FAULT_EXTRA = 4,       /* an interval < 5/8 of the previous: an extra edge */
    RATTLE_EDGE_FAULT_LOST = 5,        /* an interval > 8/5 of the previous where no gap is due:
                                          a lost edge (or a gap in the wrong place) */
    RATTLE_EDGE_FAULT_GAP_MISSING = 6, /* a normal interval where the reference gap is due */
    RATTLE_EDGE_FAULT_LOW = 7,         /* an interval slower than speed_min */
    RATTLE_EDGE_FAULT_HIGH = 8,        /* an interval faster than speed_max */
    RATTLE_EDGE_FAULT_TIMEOUT = 9      /* rattle_edge_idle(): no edge for longer than speed_min
                                          allows (shaft stopped or sensor lost) */
} rattle_edge_fault_t;

/* Event counters since init; each saturates at UINT32_MAX. */
typedef struct rattle_edge_counters {
    uint32_t edges;        /* edges accepted */
    uint32_t duplicate;    /* RATTLE_EDGE_FAULT_DUPLICATE */
    uint32_t backwards;    /* RATTLE_EDGE_FAULT_BACKWARDS */
    uint32_t stopped;      /* RATTLE_EDGE_FAULT_STOPPED (each further equal timestamp counts) */
    uint32_t extra;        /* RATTLE_EDGE_FAULT_EXTRA */
    uint32_t lost;         /* RATTLE_EDGE_FAULT_LOST */
    uint32_t gap_missing;  /* RATTLE_EDGE_FAULT_GAP_MISSING */
    uint32_t low;          /* RATTLE_EDGE_FAULT_LOW */
    uint32_t high;         /* RATTLE_EDGE_FAULT_HIGH */
    uint32_t timeout;      /* RATTLE_EDGE_FAULT_TIMEOUT */
    uint32_t resets;       /* restarts of a running tracker by a fault or rattle_edge_reset() */
    uint32_t syncs;        /* reference gaps found after a (re)start (gap configured) */
    uint32_t blocks;       /* blocks (2 revolutions) closed */
    uint32_t outputs;      /* window outputs, valid or refused */
    uint32_t unexplained;  /* windows refused for a quality below RATTLE_EST_QUALITY_MIN */
    uint32_t learned;      /* blocks used by the pitch learning */
    uint32_t learn_frozen; /* blocks not used while learning was on (not steady, excitation) */
    uint8_t last_fault;    /* rattle_edge_fault_t of the last fault */
    uint8_t pad[3];
} rattle_edge_counters_t;

/* One block harmonic q of the gap model (rattle_edge_t.harm): the closing block's sums over its
 * positions of -cos(q psi) and sin(q psi), Q1.15 (|sum| <= 400 x 32767), and the last block's
 * phasor of it divided by q, a and minus b, rad/s Q15.16 (+-INT32_MAX): its model term
 * a sin(q psi) - b cos(q psi) = a sin + bn cos. */
typedef struct rattle_edge_harm {
    int32_t nc; /* sum -cos(q psi), Q1.15 */
    int32_t s;  /* sum sin(q psi), Q1.15 */
    int32_t a;  /* a_q / q, rad/s Q15.16 */
    int32_t bn; /* -b_q / q, rad/s Q15.16 */
} rattle_edge_harm_t;

/* Edge input state; caller-allocated, opaque in use (read through rattle_edge_get()). */
typedef struct rattle_edge {
    /* configuration, derived at init */
    uint64_t k_mean;    /* 4 pi f_clk 2^16: block mean rad/s Q15.16 = k_mean / counts */
    uint64_t k_tooth;   /* 2 pi f_clk 2^16 / teeth: tooth speed Q15.16 = k_tooth / counts */
    uint32_t dt_min;    /* fewest counts per pitch (speed_max) */
    uint32_t dt_max;    /* most counts per pitch (speed_min) */
    uint32_t clock_hz;  /* Hz */
    uint16_t teeth;     /* tooth positions per revolution */
    uint16_t block_len; /* tooth positions per block, 2 teeth */
    uint8_t gap;        /* missing teeth */
    uint8_t periods;    /* excitation periods per block, 4 cylinders / strokes (1 .. 32) */
    uint8_t win_blocks;
    uint8_t settle_blocks;
    uint8_t learn_shift;
    uint8_t fill_k;    /* block harmonics in the gap model: 0 without a gap, else 1 .. 34 */
    uint8_t learn_on;  /* rattle_edge_learn(): learning requested */
    uint8_t state;     /* rattle_est_state_t */
    uint8_t has_prev;  /* prev_ts valid */
    uint8_t has_dt;    /* prev_dt: 0 unknown, 1 provisional (first interval), 2 confirmed */
    uint8_t synced;    /* block positions known (gap found, or the first block started) */
    uint8_t zero_run;  /* consecutive equal timestamps (saturating) */
    uint8_t running;   /* an edge was accepted since the last fault or reset */
    uint8_t harm_on;   /* the harmonics ratio is measured: teeth >= RATTLE_EDGE_HARM_TEETH_MIN
                          and 3 P < teeth (3 n_o below the tooth Nyquist order teeth / 2), else
                          RATTLE_EST_HARMONICS_UNMEASURED */
    uint8_t harm_wait; /* blocks to close before the next measured block (countdown) */
    uint8_t harm_pend; /* the measured block's phasors (hz) wait for the next block's mean */
    /* hot path */
    uint32_t prev_ts;   /* timer count of the last accepted edge */
    uint32_t prev_dt;   /* counts of the last pitch (a gap interval divided by gap + 1) */
    uint32_t pitch_ct;  /* mean counts per pitch of the last block (learning correction) */
    uint16_t pos;       /* position of the last accepted edge in the block, 0 .. block_len - 1 */
    uint16_t fast_gap1; /* positions after which the gap is due (UINT16_MAX without a gap) */
    uint16_t fast_gap2;
    uint16_t pad0;
    uint32_t fast_lo; /* the next interval of one pitch, counts: ceil(5/8 prev_dt) .. */
    uint32_t fast_hi; /* .. floor(8/5 prev_dt), within dt_min .. dt_max */
    uint32_t blk_t[RATTLE_EDGE_BLOCK_MAX]; /* counts since the block's first edge per position */
    int16_t corr[RATTLE_EDGE_TEETH_MAX];   /* learned position error per tooth, pitch Q1.15 */
    /* the last blocks, newest first: raw phasor (a, b), mean, counts */
    int32_t za[RATTLE_EDGE_HIST + 1u];  /* rad/s Q15.16 */
    int32_t zb[RATTLE_EDGE_HIST + 1u];  /* rad/s Q15.16 */
    int32_t zm[RATTLE_EDGE_HIST + 1u];  /* block mean, rad/s Q15.16 */
    uint32_t zt[RATTLE_EDGE_HIST + 1u]; /* block length, counts */
    /* the gap model: block harmonics q (fill_q[i] periods per block, 1 .. teeth - 1: 1 .. P
     * first, then 2 P, 3 P where below teeth), per harmonic interleaved (one load of a pair in
     * the per-position loop): rattle_edge_harm_t */
    uint8_t fill_q[RATTLE_EDGE_FILL_MAX];
    uint8_t fill_np;  /* of them consecutive from q = 1: P (0 without a gap) */
    uint8_t fill_nx;  /* the rest: fill_k - fill_np (2 P, 3 P where below teeth) */
    uint8_t fill_fit; /* blocks before the next fit of harm[]: 0 (this block) .. FIT_BLOCKS - 1 */
    rattle_q16_t harm_m; /* mean of the block harm[] was fitted on, rad/s Q15.16 */
    rattle_edge_harm_t harm[RATTLE_EDGE_FILL_MAX];
    /* the gap fill (docs/tooth-wheel.md, Method 5): the angle-domain projection kernel of the
     * block harmonics fill_q[] on the block's uniform grid, k(m) = (1 + 2 sum_q cos(2 pi q m /
     * n)) / n for m = 0 .. n / 2 (k(n - m) = k(m)), Q2.30; and (I - K_gg)^-1 over the 2 gap
     * missing positions of a block, Q8.24 (entries below 5 for every valid configuration) */
    int32_t kern[RATTLE_EDGE_TEETH_MAX + 1u];
    int32_t fill_m[2u * RATTLE_EDGE_GAP_MAX][2u * RATTLE_EDGE_GAP_MAX];
    /* finalized (ramp-corrected) phasors, newest first */
    int32_t fa[RATTLE_EDGE_HIST];
    int32_t fb[RATTLE_EDGE_HIST];
    uint32_t hist_n; /* blocks closed since the (re)start (saturating) */
    uint32_t fin_n;  /* finalized blocks since the (re)start (saturating) */
    /* output window */
    int64_t win_a;  /* sum of finalized a, rad/s Q15.16 */
    int64_t win_b;  /* sum of finalized b */
    uint64_t win_t; /* sum of block counts */
    int64_t win_r;  /* worst block residual, (rad/s)^2 Q16 */
    uint32_t win_n; /* blocks in the window */
    /* published output */
    rattle_q16_t out_omega;
    rattle_q16_t out_delta_omega;
    uint16_t out_quality;
    uint16_t out_harmonics; /* UQ4.12 as rattle_est_out_t.harmonics (UNMEASURED if !harm_on) */
    /* the harmonics ratio (docs/tooth-wheel.md, harmonics): the measured block's raw phasors
     * of the block harmonics 2 P and 3 P (a2, b2, a3, b3; the firing order's scale), rad/s
     * Q15.16, and 2 dw_2 + 3 dw_3 of the last finalized one, rad/s Q15.16 (< 2^30: |dw_q| <=
     * 2 sqrt(2) speed_max) */
    int32_t hz[4];
    uint32_t harm_amp;
    rattle_edge_counters_t counters;
} rattle_edge_t;

/* Check an edge configuration: RATTLE_OK, RATTLE_ERR_NULL, or the first failing field in *diag
 * (may be NULL) with the field noted at rattle_edge_config_t. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_check(const rattle_edge_config_t *cfg,
                                                  rattle_diag_t *diag);

/* Check cfg and initialize e (state SETTLING, counters 0, no learned corrections). On error e is
 * zeroed and every later call returns RATTLE_ERR_STATE. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_init(rattle_edge_t *e, const rattle_edge_config_t *cfg,
                                                 rattle_diag_t *diag);

/* Feed n edge timestamps (free-running 32-bit timer counts at clock_hz, wrapping) in the order
 * of capture. A bad interval is counted by kind, resets the tracker (state GAP or IMPLAUSIBLE)
 * and the next good edges start settling again; no output is ever computed across it. Returns
 * RATTLE_OK, RATTLE_ERR_NULL or RATTLE_ERR_STATE. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_push(rattle_edge_t *e, const uint32_t *ts, uint32_t n);

/* Tell the input the timer's count now (e.g. from a periodic task): if longer than one pitch at
 * speed_min (times gap + 1) has passed since the last edge, it is a TIMEOUT fault (state GAP).
 * Returns RATTLE_OK, RATTLE_ERR_NULL or RATTLE_ERR_STATE. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_idle(rattle_edge_t *e, uint32_t now);

/* Tell the input that edges were lost before the next one (e.g. a full capture ring dropped
 * them): a LOST fault (counted in lost, state GAP), and the next edge starts a new acquisition,
 * so that no interval is measured across the hole (one across it could pass for the reference
 * gap). Returns RATTLE_OK, RATTLE_ERR_NULL or RATTLE_ERR_STATE. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_lost(rattle_edge_t *e);

/* Restart settling without a fault; counted in resets. Learned corrections are kept if a gap
 * is configured (tooth identity from the gap), else dropped. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_reset(rattle_edge_t *e);

/* Request pitch learning (on != 0) or stop it. Learning runs on blocks whose block amplitude is
 * below RATTLE_EDGE_LEARN_DW_MAX of omega_m and whose mean is steady (an engine without firing
 * excitation: overrun fuel cut-off, motoring); other blocks are counted in learn_frozen.
 * RATTLE_ERR_STATE if learning is not configured (learn_shift 0). */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_learn(rattle_edge_t *e, uint8_t on);

/* Copy the current output, as rattle_est_get(): RATTLE_OK when out->state == RATTLE_EST_VALID,
 * RATTLE_ERR_NOT_READY otherwise (values 0, state, counters filled), ERR_NULL, ERR_STATE.
 * out->counters maps the edge counters: samples = edges, missing = lost + stopped + timeout,
 * gap_events = lost + stopped + timeout + gap_missing, low, high, step = duplicate + backwards +
 * extra, resets, outputs, unexplained; out->periods = excitation periods of the closed blocks. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_get(const rattle_edge_t *e, rattle_est_out_t *out);

/* The edge counters (with last_fault). RATTLE_OK, ERR_NULL, ERR_STATE. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_counters(const rattle_edge_t *e,
                                                     rattle_edge_counters_t *out);

/* Speed over the last accepted pitch, rad/s Q15.16 (0 before the first interval); pitch errors
 * not corrected. */
rattle_q16_t rattle_edge_tooth_speed(const rattle_edge_t *e);

/* Learned position error of tooth k (0 .. teeth - 1, counted from the edge after the gap), pitch
 * Q1.15 (32768 = one pitch); 0 for k out of range or e NULL. */
int32_t rattle_edge_pitch_error(const rattle_edge_t *e, uint32_t k);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_EDGE_H */
