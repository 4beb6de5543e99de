/* Names of error codes and configuration fields, for diagnostics and logs. */
#include "rattle/error.h"

const char *rattle_err_str(rattle_err_t err)
{
    switch (err) {
    case RATTLE_OK:
        return "RATTLE_OK";
    case RATTLE_ERR_NULL:
        return "RATTLE_ERR_NULL";
    case RATTLE_ERR_BELOW_MIN:
        return "RATTLE_ERR_BELOW_MIN";
    case RATTLE_ERR_ABOVE_MAX:
        return "RATTLE_ERR_ABOVE_MAX";
    case RATTLE_ERR_INCONSISTENT:
        return "RATTLE_ERR_INCONSISTENT";
    case RATTLE_ERR_OVERFLOW:
        return "RATTLE_ERR_OVERFLOW";
    case RATTLE_ERR_DOMAIN:
        return "RATTLE_ERR_DOMAIN";
    case RATTLE_ERR_DIV0:
        return "RATTLE_ERR_DIV0";
    case RATTLE_ERR_CRC:
        return "RATTLE_ERR_CRC";
    case RATTLE_ERR_LENGTH:
        return "RATTLE_ERR_LENGTH";
    case RATTLE_ERR_UNKNOWN_ID:
        return "RATTLE_ERR_UNKNOWN_ID";
    case RATTLE_ERR_SEQUENCE:
        return "RATTLE_ERR_SEQUENCE";
    case RATTLE_ERR_STALE:
        return "RATTLE_ERR_STALE";
    case RATTLE_ERR_NOT_READY:
        return "RATTLE_ERR_NOT_READY";
    case RATTLE_ERR_CAPACITY:
        return "RATTLE_ERR_CAPACITY";
    case RATTLE_ERR_VERSION:
        return "RATTLE_ERR_VERSION";
    case RATTLE_ERR_NO_CONVERGE:
        return "RATTLE_ERR_NO_CONVERGE";
    case RATTLE_ERR_STATE:
        return "RATTLE_ERR_STATE";
    case RATTLE_ERR_IO:
        return "RATTLE_ERR_IO";
    case RATTLE_ERR_PARSE:
        return "RATTLE_ERR_PARSE";
    case RATTLE_ERR_NOT_BUILT:
        return "RATTLE_ERR_NOT_BUILT";
    case RATTLE_ERR_NOT_ALLOWED:
        return "RATTLE_ERR_NOT_ALLOWED";
    case RATTLE_ERR_ALIGN:
        return "RATTLE_ERR_ALIGN";
    default:
        return "RATTLE_ERR_UNKNOWN";
    }
}

const char *rattle_field_str(rattle_field_t field)
{
    switch (field) {
    case RATTLE_FIELD_NONE:
        return "none";
    case RATTLE_FIELD_INERTIA_W:
        return "inertia_w";
    case RATTLE_FIELD_STIFFNESS:
        return "stiffness";
    case RATTLE_FIELD_ZETA:
        return "zeta";
    case RATTLE_FIELD_HALF_BACKLASH:
        return "half_backlash";
    case RATTLE_FIELD_RB_PINION:
        return "rb_pinion";
    case RATTLE_FIELD_RB_WHEEL:
        return "rb_wheel";
    case RATTLE_FIELD_PINION_RATIO:
        return "pinion_ratio";
    case RATTLE_FIELD_RMS_REF:
        return "rms_ref";
    case RATTLE_FIELD_TEETH:
        return "teeth";
    case RATTLE_FIELD_MODULE:
        return "module";
    case RATTLE_FIELD_PRESSURE_ANGLE:
        return "pressure_angle";
    case RATTLE_FIELD_IMPACT_MODEL:
        return "impact_model";
    case RATTLE_FIELD_RMS_MODEL:
        return "rms_model";
    case RATTLE_FIELD_DRAG_MODE:
        return "drag";
    case RATTLE_FIELD_DRAG_CONST:
        return "drag_torque";
    case RATTLE_FIELD_BEARING_F0:
        return "bearing_f0";
    case RATTLE_FIELD_BEARING_DM:
        return "bearing_dm";
    case RATTLE_FIELD_BEARING_T1:
        return "bearing_t1";
    case RATTLE_FIELD_CHURN_DENSITY:
        return "oil_density";
    case RATTLE_FIELD_CHURN_AREA:
        return "churn_area";
    case RATTLE_FIELD_CHURN_DEPTH:
        return "churn_depth";
    case RATTLE_FIELD_CHURN_DIAMETER:
        return "churn_diameter";
    case RATTLE_FIELD_CHURN_VOLUME:
        return "oil_volume";
    case RATTLE_FIELD_CHURN_RADIUS:
        return "churn_radius";
    case RATTLE_FIELD_OIL_NU40:
        return "nu40";
    case RATTLE_FIELD_OIL_NU100:
        return "nu100";
    case RATTLE_FIELD_OIL_TEMP:
        return "oil_temp";
    case RATTLE_FIELD_CYLINDERS:
        return "cylinders";
    case RATTLE_FIELD_STROKES:
        return "strokes";
    case RATTLE_FIELD_SAMPLE_RATE:
        return "sample_rate";
    case RATTLE_FIELD_SPEED_MIN:
        return "speed_min";
    case RATTLE_FIELD_SPEED_MAX:
        return "speed_max";
    case RATTLE_FIELD_SPEED_STEP:
        return "speed_step_max";
    case RATTLE_FIELD_AVERAGING:
        return "avg_periods";
    case RATTLE_FIELD_SETTLE:
        return "settle_periods";
    case RATTLE_FIELD_EDGE_CLOCK:
        return "edge_clock";
    case RATTLE_FIELD_EDGE_TEETH:
        return "edge_teeth";
    case RATTLE_FIELD_EDGE_GAP:
        return "edge_gap";
    case RATTLE_FIELD_EDGE_LEARN:
        return "edge_learn";
    case RATTLE_FIELD_PAIR_COUNT:
        return "pairs";
    case RATTLE_FIELD_CALIBRATION:
        return "calibration";
    case RATTLE_FIELD_TIMEOUT:
        return "timeout";
    default:
        return "unknown";
    }
}
