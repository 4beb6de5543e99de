/* Scenario INI loader (see scenario.h). */
#include "scenario.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct ctx {
    sim_scenario_t *s;
    char *err;
    size_t errlen;
    bool failed;
    char why[256];
    char sec[64], key[64];
    FILE *f;       /* the scenario file */
    unsigned line; /* line just read (inih passes none to the handler) */
} ctx_t;

static int fail(ctx_t *c, const char *sec, const char *key, const char *why)
{
    if (!c->failed) {
        c->failed = true;
        snprintf(c->why, sizeof c->why, "%s", why);
        snprintf(c->sec, sizeof c->sec, "%s", sec);
        snprintf(c->key, sizeof c->key, "%s", key);
    }
    return 0;
}

/* Parse a finite number in [lo, hi]; on failure write the reason. */
static bool num(const char *v, double lo, double hi, double *out, char *why, size_t n)
{
    char *end = NULL;
    errno = 0;
    double x = strtod(v, &end);
    while (end != NULL && (*end == ' ' || *end == '\t')) {
        ++end;
    }
    if (end == v || end == NULL || *end != '\0' || errno != 0 || !isfinite(x)) {
        snprintf(why, n, "'%s' is not a number", v);
        return false;
    }
    if (x < lo || x > hi) {
        snprintf(why, n, "%g outside [%g, %g]", x, lo, hi);
        return false;
    }
    *out = x;
    return true;
}

static bool resolve(const char *base, const char *rel, char *out, size_t n)
{
    if (rel[0] == '/') {
        return (size_t)snprintf(out, n, "%s", rel) < n;
    }
    const char *slash = strrchr(base, '/');
    int dir = slash ? (int)(slash - base) : 0;
    if (slash == NULL) {
        return (size_t)snprintf(out, n, "%s", rel) < n;
    }
    return (size_t)snprintf(out, n, "%.*s/%s", dir, base, rel) < n;
}

/* A numeric key: table-driven. */
typedef struct numkey {
    const char *sec, *key;
    size_t off;
    double lo, hi;
} numkey_t;

#define OFF(f) offsetof(sim_scenario_t, f)
static const numkey_t numkeys[] = {
    {"scenario", "duration", OFF(duration), 1e-3, 3600.0},
    {"scenario", "settle", OFF(settle), 0.0, 3600.0},
    {"drive", "clutch_stiffness", OFF(clutch_k), 1.0, 1e12},
    {"drive", "clutch_damping", OFF(clutch_c), 0.0, 1e7},
    {"drive", "inertia_shaft", OFF(inertia_shaft), 1e-6, 1e4},
    {"plant", "drag_torque", OFF(drag_torque), 0.0, 100.0},
    {"plant", "oil_temp", OFF(oil_temp), -40.0, 150.0},
    {"plant", "tol_t", OFF(tol_t), 1e-16, 1e-6},
    {"plant", "dt_min", OFF(dt_min), 1e-12, 1e-5},
    {"plant", "drag_dt", OFF(drag_dt), 1e-7, 1e-2},
    {"plant", "rk4_steps", OFF(rk4_steps), 20.0, 100000.0},
    {"sensor", "rate", OFF(rate), 100.0, 100000.0},
    {"sensor", "noise", OFF(noise), 0.0, 100.0},
    {"sensor", "missing", OFF(missing), 0.0, 1.0},
    {"sensor", "quantum", OFF(quantum), 0.0, 10.0},
    {"sensor", "oil_temp_noise", OFF(oil_temp_noise), 0.0, 50.0},
    {"output", "trace_rate", OFF(trace_rate), 0.0, 1e7},
    {"wheel", "teeth", OFF(wheel_teeth), 8.0, 200.0},
    {"wheel", "gap", OFF(wheel_gap), 0.0, 2.0},
    {"wheel", "pitch_error", OFF(wheel_pitch), 0.0, 1.0},
    {"wheel", "runout", OFF(wheel_runout), 0.0, 0.05},
    {"wheel", "clock", OFF(wheel_clock), 1e6, 8e7},
    {"wheel", "jitter", OFF(wheel_jitter), 0.0, 1e-4},
};

static int handler(void *user, const char *sec, const char *key, const char *v)
{
    ctx_t *c = user;
    sim_scenario_t *s = c->s;
    char why[200];
    if (c->failed) {
        return 0;
    }
    for (size_t i = 0; i < sizeof numkeys / sizeof numkeys[0]; ++i) {
        const numkey_t *k = &numkeys[i];
        if (strcmp(sec, k->sec) == 0 && strcmp(key, k->key) == 0) {
            double *dst = (double *)(void *)((char *)s + k->off);
            if (!num(v, k->lo, k->hi, dst, why, sizeof why)) {
                return fail(c, sec, key, why);
            }
            if (strcmp(sec, "wheel") == 0 &&
                (strcmp(key, "teeth") == 0 || strcmp(key, "gap") == 0) && *dst != floor(*dst)) {
                return fail(c, sec, key, "must be a whole number");
            }
            if (dst == &s->rate) {
                if (*dst != floor(*dst)) {
                    snprintf(why, sizeof why,
                             "%g is not a whole number of Hz (as the gearbox's [sensor] "
                             "sample_rate: the bus and rattle-analyze carry whole Hz)",
                             *dst);
                    return fail(c, sec, key, why);
                }
                s->rate_line = c->line;
            }
            return 1;
        }
    }
    if (strcmp(sec, "wheel") == 0 && (strcmp(key, "count0") == 0 || strcmp(key, "seed") == 0)) {
        double x;
        if (!num(v, 0.0, 4294967295.0, &x, why, sizeof why) || x != floor(x)) {
            return fail(c, sec, key, "must be an integer 0 .. 4294967295");
        }
        if (strcmp(key, "seed") == 0) {
            s->wheel_seed = (unsigned long)x;
            s->wheel_seed_set = true;
        } else {
            s->wheel_count0 = (unsigned long)x;
        }
        return 1;
    }
    if (strcmp(sec, "scenario") == 0) {
        if (strcmp(key, "name") == 0) {
            snprintf(s->name, sizeof s->name, "%s", v);
            return 1;
        }
        if (strcmp(key, "gearbox") == 0) {
            if (!resolve(s->path, v, s->gearbox, sizeof s->gearbox)) {
                return fail(c, sec, key, "path too long");
            }
            return 1;
        }
        if (strcmp(key, "seed") == 0) {
            double x;
            if (!num(v, 0.0, 4294967295.0, &x, why, sizeof why) || x != floor(x)) {
                return fail(c, sec, key, "must be an integer 0 .. 4294967295");
            }
            s->seed = (unsigned long)x;
            return 1;
        }
    } else if (strcmp(sec, "drive") == 0) {
        if (strcmp(key, "mode") == 0) {
            if (strcmp(v, "kinematic") == 0) {
                s->drive_mode = SIM_DRIVE_KINEMATIC;
            } else if (strcmp(v, "driveline") == 0) {
                s->drive_mode = SIM_DRIVE_DRIVELINE;
            } else {
                return fail(c, sec, key, "must be kinematic or driveline");
            }
            return 1;
        }
        if (strcmp(key, "omega_m") == 0) {
            if (!num(v, 1.0, 1000.0, &s->drive.omega_m, why, sizeof why)) {
                return fail(c, sec, key, why);
            }
            s->omega_m_set = true;
            s->omega_m_line = c->line;
            return 1;
        }
        if (strcmp(key, "profile") == 0) {
            if (!resolve(s->path, v, s->profile, sizeof s->profile)) {
                return fail(c, sec, key, "path too long");
            }
            return 1;
        }
        static const char *const pre[3] = {"order", "amp", "phase"};
        for (unsigned p = 0; p < 3; ++p) {
            size_t l = strlen(pre[p]);
            if (strncmp(key, pre[p], l) == 0 && key[l] >= '1' && key[l] <= '8' &&
                key[l + 1] == '\0') {
                unsigned i = (unsigned)(key[l] - '1');
                double lo = p == 0 ? 0.01 : (p == 1 ? 0.0 : -100.0);
                double hi = p == 0 ? 64.0 : (p == 1 ? 500.0 : 100.0);
                double *dst =
                    p == 0 ? &s->drive.order[i] : (p == 1 ? &s->drive.amp[i] : &s->drive.phase[i]);
                if (!num(v, lo, hi, dst, why, sizeof why)) {
                    return fail(c, sec, key, why);
                }
                if (i + 1 > s->drive.n) {
                    s->drive.n = i + 1;
                }
                if (p == 0 && i == 0) {
                    s->order1_line = c->line;
                }
                s->orders_set = true;
                return 1;
            }
        }
    } else if (strcmp(sec, "plant") == 0) {
        if (strcmp(key, "damping") == 0) {
            if (strcmp(v, "contact") == 0) {
                s->damping_always = false;
            } else if (strcmp(v, "always") == 0) {
                s->damping_always = true;
            } else {
                return fail(c, sec, key, "must be contact or always");
            }
            return 1;
        }
        if (strcmp(key, "drag") == 0) {
            if (strcmp(v, "gearbox") == 0) {
                s->drag = SIM_DRAG_GEARBOX;
            } else if (strcmp(v, "constant") == 0) {
                s->drag = SIM_DRAG_CONSTANT;
            } else {
                return fail(c, sec, key, "must be gearbox or constant");
            }
            return 1;
        }
    } else if (strcmp(sec, "sensor") == 0) {
        if (strcmp(key, "trans_state") == 0) {
            static const char *const names[3] = {"neutral", "in_gear", "shifting"};
            for (int i = 0; i < 3; ++i) {
                if (strcmp(v, names[i]) == 0) {
                    s->trans_state = i;
                    return 1;
                }
            }
            return fail(c, sec, key, "must be neutral, in_gear or shifting");
        }
        if (strcmp(key, "clutch_engaged") == 0 || strcmp(key, "idle") == 0) {
            bool *dst = key[0] == 'c' ? &s->clutch_engaged : &s->idle;
            if (strcmp(v, "0") == 0 || strcmp(v, "1") == 0) {
                *dst = v[0] == '1';
                return 1;
            }
            return fail(c, sec, key, "must be 0 or 1");
        }
    } else {
        /* a section with numeric keys only (e.g. [wheel]) is known: the key is what is wrong */
        for (size_t i = 0; i < sizeof numkeys / sizeof numkeys[0]; ++i) {
            if (strcmp(sec, numkeys[i].sec) == 0) {
                return fail(c, sec, key, "unknown key");
            }
        }
        return fail(c, sec, key, "unknown section");
    }
    return fail(c, sec, key, "unknown key");
}

void sim_scenario_defaults(sim_scenario_t *s)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "unnamed");
    s->duration = 1.0;
    s->settle = 0.25;
    s->seed = 1;
    s->drive_mode = SIM_DRIVE_KINEMATIC;
    s->drag = SIM_DRAG_GEARBOX;
    s->drag_torque = (double)NAN;
    s->oil_temp = (double)NAN;
    s->clutch_k = (double)NAN;
    s->clutch_c = (double)NAN;
    s->inertia_shaft = (double)NAN;
    s->rate = (double)NAN;
    s->quantum = 0.01;
    s->clutch_engaged = true;
    s->idle = true;
    s->trace_rate = 20000.0;
    s->wheel_teeth = 60.0;
    s->wheel_gap = 2.0;
    s->wheel_pitch = 0.05;
    s->wheel_runout = 0.0;
    s->wheel_clock = 1e6;
    s->wheel_jitter = 0.0;
    s->wheel_count0 = 4294000000ul;
}

/* inih's reader (fgets), counting the lines for the checks made after the parse */
static char *read_line(char *str, int num, void *stream)
{
    ctx_t *c = stream;
    char *r = fgets(str, num, c->f);
    if (r != NULL) {
        ++c->line;
    }
    return r;
}

bool sim_scenario_load(const char *path, sim_scenario_t *s, char *err, size_t errlen)
{
    sim_scenario_defaults(s);
    snprintf(s->path, sizeof s->path, "%s", path);
    ctx_t c = {s, err, errlen, false, "", "", "", NULL, 0};
    c.f = fopen(path, "r");
    if (c.f == NULL) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return false;
    }
    int rc = ini_parse_stream(read_line, &c, handler, &c);
    fclose(c.f);
    if (rc != 0 || c.failed) {
        if (c.failed) {
            snprintf(err, errlen, "%s:%d: [%s] %s: %s", path, rc, c.sec, c.key, c.why);
        } else {
            snprintf(err, errlen, "%s:%d: syntax error", path, rc);
        }
        return false;
    }
    if (s->gearbox[0] == '\0') {
        snprintf(err, errlen, "%s: [scenario] gearbox: missing (path of the gearbox INI)", path);
        return false;
    }
    if (s->wheel_gap > floor(s->wheel_teeth / 8.0)) {
        snprintf(err, errlen, "%s: [wheel] gap: %g missing teeth on %g teeth (at most teeth / 8)",
                 path, s->wheel_gap, s->wheel_teeth);
        return false;
    }
    if (!(s->settle < s->duration)) {
        snprintf(err, errlen, "%s: [scenario] settle: %g s must be below duration %g s", path,
                 s->settle, s->duration);
        return false;
    }
    for (unsigned i = 0; i < s->drive.n; ++i) {
        if (!(s->drive.order[i] > 0.0)) {
            snprintf(err, errlen, "%s: [drive] order%u: missing (amp%u or phase%u given)", path,
                     i + 1, i + 1, i + 1);
            return false;
        }
    }
    if (s->drag == SIM_DRAG_CONSTANT && isnan(s->drag_torque)) {
        snprintf(err, errlen, "%s: [plant] drag_torque: missing (required with drag = constant)",
                 path);
        return false;
    }
    if (s->drive_mode == SIM_DRIVE_DRIVELINE && isnan(s->clutch_k)) {
        snprintf(err, errlen, "%s: [drive] clutch_stiffness: missing (required for driveline)",
                 path);
        return false;
    }
    if (s->profile[0] != '\0') {
        char e2[300];
        if (!sim_profile_load(s->profile, &s->prof_t, &s->prof_w, &s->prof_n, e2, sizeof e2)) {
            snprintf(err, errlen, "%s: [drive] profile: %s", path, e2);
            return false;
        }
    }
    return true;
}

bool sim_profile_load(const char *path, double **t, double **w, size_t *n, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(err, errlen, "%s: cannot open", path);
        return false;
    }
    size_t cap = 0, len = 0;
    double *tt = NULL, *ww = NULL;
    char line[256];
    unsigned lineno = 0;
    bool ok = true;
    while (ok && fgets(line, sizeof line, f) != NULL) {
        ++lineno;
        char *end;
        double a = strtod(line, &end);
        if (end == line) {
            if (lineno == 1) {
                continue; /* header */
            }
            snprintf(err, errlen, "%s:%u: expected 't,omega'", path, lineno);
            ok = false;
            break;
        }
        if (*end != ',') {
            snprintf(err, errlen, "%s:%u: expected ',' after the time", path, lineno);
            ok = false;
            break;
        }
        char *p2 = end + 1;
        double b = strtod(p2, &end);
        if (end == p2 || !isfinite(a) || !isfinite(b) || b < 0.0) {
            snprintf(err, errlen, "%s:%u: bad speed (finite rad/s >= 0 expected)", path, lineno);
            ok = false;
            break;
        }
        if (len > 0 && !(a > tt[len - 1])) {
            snprintf(err, errlen, "%s:%u: times must increase strictly", path, lineno);
            ok = false;
            break;
        }
        if (len == cap) {
            cap = cap ? 2 * cap : 1024;
            double *nt = realloc(tt, cap * sizeof *nt);
            double *nw = nt ? realloc(ww, cap * sizeof *nw) : NULL;
            if (nt) {
                tt = nt;
            }
            if (nw == NULL) {
                snprintf(err, errlen, "%s: out of memory", path);
                ok = false;
                break;
            }
            ww = nw;
        }
        tt[len] = a;
        ww[len] = b;
        ++len;
    }
    fclose(f);
    if (ok && len < 2) {
        snprintf(err, errlen, "%s: needs at least two points", path);
        ok = false;
    }
    if (!ok) {
        free(tt);
        free(ww);
        return false;
    }
    *t = tt;
    *w = ww;
    *n = len;
    return true;
}

void sim_scenario_free(sim_scenario_t *s)
{
    free(s->prof_t);
    free(s->prof_w);
    s->prof_t = s->prof_w = NULL;
    s->prof_n = 0;
}
