/* Sensor model of rattle-sim: the measured shaft speed sampled at the configured rate, with
 * Gaussian noise, quantisation to the bus resolution and randomly missing samples; plus a
 * deterministic random generator (splitmix64) so that every run is reproducible from its seed. */
#ifndef RATTLE_SIM_SENSOR_H
#define RATTLE_SIM_SENSOR_H

#include <stdbool.h>
#include <stdint.h>

typedef struct sim_rng {
    uint64_t s;
} sim_rng_t;

void sim_rng_seed(sim_rng_t *r, uint64_t seed);
double sim_rng_uniform(sim_rng_t *r); /* [0, 1) */
double sim_rng_normal(sim_rng_t *r);  /* N(0, 1), Box-Muller */

typedef struct sim_sensor {
    double rate;    /* Hz, > 0 */
    double noise;   /* rad/s RMS, >= 0 */
    double missing; /* probability 0 .. 1 */
    double quantum; /* rad/s, 0 = no quantisation */
    sim_rng_t rng;
    unsigned long n, n_missing;
} sim_sensor_t;

void sim_sensor_init(sim_sensor_t *s, double rate, double noise, double missing, double quantum,
                     uint64_t seed);

/* One measurement of true_speed (rad/s): false if the sample is missing, else *out holds the
 * noisy, quantised value (rad/s, never negative). */
bool sim_sensor_sample(sim_sensor_t *s, double true_speed, double *out);

#endif /* RATTLE_SIM_SENSOR_H */
