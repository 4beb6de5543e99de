/* The recorded fixed-point vectors: inputs and the HOST build's results, generated at build time
 * by fix_vectors_gen.c into <build>/gen/fix_vectors.c. */
#ifndef RATTLE_FIX_VECTORS_H
#define RATTLE_FIX_VECTORS_H

#include <stdint.h>

#include "fix_eval.h"

typedef struct fv_vector {
    fv_in_t in;
    fv_out_t want; /* host result */
} fv_vector_t;

extern const fv_vector_t fv_vectors[];
extern const uint32_t fv_vector_count;

#endif /* RATTLE_FIX_VECTORS_H */
