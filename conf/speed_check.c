/* Whether the estimator can measure a given mean pinion speed with the file's sensor: the one
 * check behind the INI's idle point (gearbox_load.c), rattle-calib's --speed and rattle-sim's
 * scenario (its omega_m at its own sample rate). */
#include <stdio.h>

#include "rattle_conf/gearbox.h"

rattle_conf_speed_t rattle_conf_check_speed(const rattle_conf_gearbox_t *conf, double speed,
                                            const char *what, char *msg, size_t msglen)
{
    return rattle_conf_check_speed_rate(conf, speed, conf->sample_rate, what, msg, msglen);
}

rattle_conf_speed_t rattle_conf_check_speed_rate(const rattle_conf_gearbox_t *conf, double speed,
                                                 double rate, const char *what, char *msg,
                                                 size_t msglen)
{
    if (conf->speed_min < conf->speed_max &&
        !(speed >= conf->speed_min && speed <= conf->speed_max)) {
        (void)snprintf(msg, msglen,
                       "%s %g rad/s is outside the sensor range [sensor] speed_min %g .. "
                       "speed_max %g rad/s (rpm typed as rad/s? 1 rpm = 0.10472 rad/s)",
                       what, speed, conf->speed_min, conf->speed_max);
        return RATTLE_CONF_SPEED_RANGE;
    }
    /* an engine or sensor outside its own range is left to that field's message */
    if (conf->cylinders < 1u || conf->cylinders > 16u ||
        (conf->strokes != 2u && conf->strokes != 4u) || !(rate >= 500.0)) {
        return RATTLE_CONF_SPEED_OK;
    }
    const double order = 2.0 * (double)conf->cylinders / (double)conf->strokes;
    const double per_period = rate * 6.283185307179586 / (order * speed);
    if (per_period < 4.0) {
        (void)snprintf(msg, msglen,
                       "[sensor] sample_rate %g Hz gives %.2f samples per excitation period at "
                       "%s %g rad/s (order %g): at least 4 needed",
                       rate, per_period, what, speed, order);
        return RATTLE_CONF_SPEED_RATE;
    }
    return RATTLE_CONF_SPEED_OK;
}
