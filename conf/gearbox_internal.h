/* Internal to conf/: the key tables and helpers shared by the loader and the conversions. */
#ifndef RATTLE_CONF_GEARBOX_INTERNAL_H
#define RATTLE_CONF_GEARBOX_INTERNAL_H

#include "rattle_conf/gearbox.h"

typedef enum conf_section {
    CONF_SEC_NONE = 0,
    CONF_SEC_GEARBOX,
    CONF_SEC_ENGINE,
    CONF_SEC_OIL,
    CONF_SEC_SENSOR,
    CONF_SEC_PAIR,
    CONF_SEC_COUNT
} conf_section_t;

typedef enum conf_type { CONF_T_REAL, CONF_T_UINT, CONF_T_TEXT, CONF_T_ENUM } conf_type_t;

/* Indices of the non-pair keys in rattle_conf_gearbox_t.line[]. */
enum {
    CONF_G_NAME = 0,
    CONF_G_CYLINDERS,
    CONF_G_STROKES,
    CONF_G_IDLE_SPEED,
    CONF_G_IDLE_DELTA,
    CONF_G_NU40,
    CONF_G_NU100,
    CONF_G_DENSITY,
    CONF_G_OIL_TEMP,
    CONF_G_SAMPLE_RATE,
    CONF_G_SPEED_MIN,
    CONF_G_SPEED_MAX,
    CONF_G_SPEED_STEP_MAX,
    CONF_G_AVG_PERIODS,
    CONF_G_SETTLE_PERIODS,
    CONF_G_KEYS
};

typedef struct conf_key { /* members ordered by alignment: no padding holes */
    const char *name;     /* key as written in the file */
    const char *unit;     /* unit and range, for messages and docs */
    const char *words[3]; /* CONF_T_ENUM: words for values 0, 1 (and 2, or NULL) */
    size_t off;           /* offset of the value in the pair / gearbox struct */
    conf_section_t sec;   /* section it belongs to */
    conf_type_t type;     /* how the value is parsed */
    unsigned index;       /* rattle_conf_pair_key_t or CONF_G_* */
    int required;         /* 1: missing is an error (alternatives are checked separately) */
    rattle_field_t field; /* library field the key converts to */
} conf_key_t;

conf_section_t conf_section_find(const char *name);
const char *conf_section_name(conf_section_t s);
const conf_key_t *conf_key_find(conf_section_t s, const char *name);
unsigned conf_keys(conf_section_t s, const conf_key_t **keys);
/* Key converting to library field f (pair keys for pair fields), NULL if none. */
const conf_key_t *conf_key_for_field(rattle_field_t f);
unsigned *conf_key_line(rattle_conf_gearbox_t *g, int pair, const conf_key_t *k);
void *conf_key_dst(rattle_conf_gearbox_t *g, int pair, const conf_key_t *k);

void conf_gearbox_defaults(rattle_conf_gearbox_t *g);
void conf_pair_defaults(rattle_conf_pair_t *p);
/* Alternatives and derived values of one pair; on error writes "path:line: ..." to msg. */
rattle_err_t conf_pair_finish(const rattle_conf_gearbox_t *g, rattle_conf_pair_t *p, char *msg,
                              size_t msglen);

#endif
