/* The recorded edge stream of the edge replay test, generated at build time by edge_gen.c (host)
 * into <build>/gen/edge_stream.c: a script of captured timer counts and main-loop passes. The
 * target image (edge_main.c) plays it through the capture interrupt and the ring into the edge
 * input; the host generator played the same script straight into the host build of lib and
 * wrote what it printed to <build>/gen/edge_expected.txt. */
#ifndef RATTLE_EDGE_STREAM_H
#define RATTLE_EDGE_STREAM_H

#include <stdint.h>

#include "rattle/edge.h"

typedef enum es_kind {
    ES_EDGE = 0,  /* v: the captured timer count of one edge (the capture interrupt) */
    ES_PASS = 1,  /* v: the timer count now; one main-loop pass: drain, rattle_edge_idle(v) */
    ES_LEARN = 2, /* v: rattle_edge_learn(e, v) (0 off, 1 on: the engine does not fire) */
    ES_KIND_COUNT
} es_kind_t;

typedef struct es_rec {
    uint32_t kind; /* es_kind_t */
    uint32_t v;
} es_rec_t;

extern const rattle_edge_config_t es_config; /* the edge input's configuration */
extern const es_rec_t es_records[];          /* the script, in order */
extern const uint32_t es_record_count;

#endif /* RATTLE_EDGE_STREAM_H */
