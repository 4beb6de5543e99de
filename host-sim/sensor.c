/* Sensor model (see sensor.h). */
#include "sensor.h"

#include <math.h>

void sim_rng_seed(sim_rng_t *r, uint64_t seed)
{
    r->s = seed ^ 0x9E3779B97F4A7C15ull;
}

static uint64_t next(sim_rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double sim_rng_uniform(sim_rng_t *r)
{
    return (double)(int64_t)(next(r) >> 11) * 0x1.0p-53; /* < 2^53: signed, the same value */
}

double sim_rng_normal(sim_rng_t *r)
{
    double u1 = 1.0 - sim_rng_uniform(r), u2 = sim_rng_uniform(r);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

void sim_sensor_init(sim_sensor_t *s, double rate, double noise, double missing, double quantum,
                     uint64_t seed)
{
    s->rate = rate;
    s->noise = noise;
    s->missing = missing;
    s->quantum = quantum;
    sim_rng_seed(&s->rng, seed);
    s->n = 0;
    s->n_missing = 0;
}

bool sim_sensor_sample(sim_sensor_t *s, double true_speed, double *out)
{
    s->n++;
    double v = true_speed + (s->noise > 0.0 ? s->noise * sim_rng_normal(&s->rng) : 0.0);
    bool miss = s->missing > 0.0 && sim_rng_uniform(&s->rng) < s->missing;
    if (miss) {
        s->n_missing++;
        return false;
    }
    if (s->quantum > 0.0) {
        v = s->quantum * floor(v / s->quantum + 0.5);
    }
    *out = v < 0.0 ? 0.0 : v;
    return true;
}
