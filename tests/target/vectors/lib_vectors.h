/* The recorded stateful lib vectors, generated at build time by lib_vectors_gen.c into
 * <build>/gen/lib_vectors.c (inputs and the host build's output words). */
#ifndef RATTLE_LIB_VECTORS_H
#define RATTLE_LIB_VECTORS_H

#include <stdint.h>

#include "lib_eval.h"

extern const lv_rec_t lv_records[];
extern const uint32_t lv_record_count;

#endif /* RATTLE_LIB_VECTORS_H */
