/* Double-precision twin of the edge input (rattle/edge.h): the same interval checks, block
 * positions, gap fill (least squares over the block's present positions), phasor, drift correction,
 * residual, windows and pitch learning, in double with exact trigonometry. Host only; the reference
 * of tests/edge. */
#ifndef RATTLE_REF_EDGE_H
#define RATTLE_REF_EDGE_H

#include <stdint.h>

#include "rattle/edge.h"
#include "rattle/advanced/estimator.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reference edge input state (caller-allocated); times in timer counts, speeds in rad/s. */
typedef struct rattle_ref_edge {
    double clock, dt_min, dt_max;
    unsigned teeth, gap, block_len, periods, win_blocks, settle_blocks, learn_shift;
    int learn_on, state, has_prev, has_dt, synced, zero_run, running;
    uint32_t prev_ts;
    double prev_dt, pitch_ct;
    unsigned pos;
    double blk_t[RATTLE_EDGE_BLOCK_MAX];
    double corr[RATTLE_EDGE_TEETH_MAX]; /* pitch fractions */
    double za[RATTLE_EDGE_HIST + 1], zb[RATTLE_EDGE_HIST + 1], zm[RATTLE_EDGE_HIST + 1];
    double zt[RATTLE_EDGE_HIST + 1];
    double fa[RATTLE_EDGE_HIST], fb[RATTLE_EDGE_HIST];
    double ha[RATTLE_EDGE_FILL_MAX], hb[RATTLE_EDGE_FILL_MAX]; /* the fit block's phasors of the
                          block harmonics fill_q[] (the gap model) */
    double hm;                                                 /* the fit block's mean, rad/s */
    unsigned
        fill_fit; /* blocks before the next fit: 0 (this block) .. RATTLE_EDGE_FIT_BLOCKS - 1 */
    double kern[RATTLE_EDGE_BLOCK_MAX];    /* the gap fill's projection kernel k(m) */
    double fill_m[4][4];                   /* (I - K_gg)^-1 over the gap positions */
    unsigned gap_pos[4], n_gap;            /* the missing positions of a block (2 gap) */
    unsigned fill_k;                       /* block harmonics of the gap model (0 without a gap) */
    unsigned fill_q[RATTLE_EDGE_FILL_MAX]; /* their numbers */
    unsigned hist_n, fin_n, win_n;
    double win_a, win_b, win_t, win_r;
    double out_omega, out_dw, out_q;
    /* the harmonics ratio (as rattle_edge_t): measured at all (3 P < teeth), blocks before the
     * next measured one, a measured block waiting for its neighbour's mean, its raw phasors of
     * 2 P and 3 P (a2, b2, a3, b3, rad/s), 2 dw_2 + 3 dw_3 (rad/s), and h of the output */
    int harm_on;
    unsigned harm_wait;
    int harm_pend;
    double hz[4], harm_amp, out_h;
    rattle_edge_counters_t counters;
} rattle_ref_edge_t;

/* Initialize from cfg (checked with rattle_edge_check()); 0 on success, -1 if rejected. */
int rattle_ref_edge_init(rattle_ref_edge_t *e, const rattle_edge_config_t *cfg);
/* Feed n timestamps (as rattle_edge_push()). */
void rattle_ref_edge_push(rattle_ref_edge_t *e, const uint32_t *ts, uint32_t n);
/* Edges lost before the next one (as rattle_edge_lost()): a LOST fault, and the next edge
 * starts a new acquisition. */
void rattle_ref_edge_lost(rattle_ref_edge_t *e);
/* Learning on / off (as rattle_edge_learn()). */
void rattle_ref_edge_learn(rattle_ref_edge_t *e, int on);
/* Output as rattle_edge_get() (values Q15.16 rounded from the double results, harmonics UQ4.12
 * rounded from out_h, saturating; UNMEASURED as the fixed-point input); 0 when valid. */
int rattle_ref_edge_get(const rattle_ref_edge_t *e, rattle_est_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_EDGE_H */
