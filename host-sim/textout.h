/* Buffered text output of rattle-sim's files: rows are built in a 64 KiB buffer with the fast
 * number formats of numfmt.h and written in large blocks. With ref = true every number goes
 * through snprintf with the same conversion instead (the reference the fast formats are tested
 * against, `rattle-sim run --printf`). A write error is remembered and reported at close. */
#ifndef RATTLE_SIM_TEXTOUT_H
#define RATTLE_SIM_TEXTOUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef struct sim_out sim_out_t;

/* Create path for writing; NULL (message in err) if it cannot be created. */
sim_out_t *sim_out_open(const char *path, bool ref, char *err, size_t errlen);

/* The same on an open stream (not closed by sim_out_close; stdout, a test's memory stream). */
sim_out_t *sim_out_wrap(FILE *f, const char *name, bool ref);

/* Flush and close; false (message in err naming the file) if any write failed. NULL: true. */
bool sim_out_close(sim_out_t *o, char *err, size_t errlen);

/* Buffer at most bytes (1 .. 64 KiB) instead of 64 KiB: a log followed live. */
void sim_out_set_block(sim_out_t *o, size_t bytes);

/* False once a write to the file has failed (the rest is discarded; sim_out_close reports it). */
bool sim_out_ok(const sim_out_t *o);

void sim_out_str(sim_out_t *o, const char *s);              /* text as is */
void sim_out_chr(sim_out_t *o, char c);                     /* one character */
void sim_out_int(sim_out_t *o, long v);                     /* "%ld" */
void sim_out_hex(sim_out_t *o, unsigned v, unsigned width); /* "%0*X", v < 16^width, width 1 .. 8 */
void sim_out_hex_bytes(sim_out_t *o, const unsigned char *b, unsigned n); /* "%02X" each, n <= 64 */
void sim_out_fixed(sim_out_t *o, double x, unsigned dec);                 /* "%.*f", dec 0 .. 12 */
void sim_out_exp(sim_out_t *o, double x, unsigned dec);                   /* "%.*e", dec 0 .. 15 */
void sim_out_gen(sim_out_t *o, double x, unsigned prec);                  /* "%.*g", prec 1 .. 16 */

#endif /* RATTLE_SIM_TEXTOUT_H */
