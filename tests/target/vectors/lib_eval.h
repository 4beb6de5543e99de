/* Bit-exact vectors for the stateful parts of lib: the estimator over a recorded sample stream,
 * and the drag and oil models over recorded (speed, temperature) points. One record = up to 3
 * input words and 7 output words. lib_eval.c runs a record through lib; the SAME file is
 * compiled into the host generator (host build of lib -> expected words) and into the on-target
 * test (ARM build -> compared word for word). Records are evaluated in table order: the
 * estimator's state carries from one record to the next, as in a real stream. */
#ifndef RATTLE_LIB_EVAL_H
#define RATTLE_LIB_EVAL_H

#include <stdint.h>

#include "rattle/advanced/estimator.h"

typedef enum lv_kind {
    LV_EST_PUSH = 0, /* in: 3 samples (Q15.16, INT32_MIN = missing); out: the estimator output */
    LV_EST_GAP,      /* in[0]: missing samples reported; out: the estimator output */
    LV_DRAG,         /* in: wheel speed Q15.16, oil temp Q15.16, param set 0..1; out: drag */
    LV_OIL,          /* in[0]: oil temp Q15.16; out[0] viscosity UQ16.16, out[1] err */
    LV_REPORT,       /* in: dw Q15.16, omega_m Q15.16, pair seed; out: a per-pair report of a
                        pair drawn from the seed (every impact model, rebound most often) */
    LV_KIND_COUNT
} lv_kind_t;

typedef struct lv_rec {
    uint32_t kind; /* lv_kind_t */
    uint32_t in[3];
    uint32_t out[7];
} lv_rec_t;

/* State carried between records (the estimator). */
typedef struct lv_ctx {
    rattle_est_t est;
    int32_t init_err;
} lv_ctx_t;

/* Initialise the estimator with the vectors' fixed configuration. */
void lv_init(lv_ctx_t *ctx);

/* Evaluate rec->kind / rec->in; write the 7 result words to out. */
void lv_eval(lv_ctx_t *ctx, const lv_rec_t *rec, uint32_t out[7]);

/* Name of a kind, for reports. */
const char *lv_kind_name(uint32_t kind);

#endif /* RATTLE_LIB_EVAL_H */
