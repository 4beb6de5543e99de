/* Buffered text output (see textout.h). */
#include "textout.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "numfmt.h"

#define OUT_BUF (64u * 1024u)

struct sim_out {
    FILE *f;
    bool own;     /* fclose at the end */
    bool ref;     /* snprintf instead of the fast formats */
    bool failed;  /* a write failed */
    int err_no;   /* errno of the first failed write */
    size_t n;     /* bytes in buf */
    size_t block; /* bytes buffered at most (OUT_BUF, or less for a live log) */
    char name[512];
    char buf[OUT_BUF];
};

static void flush(sim_out_t *o)
{
    if (o->n > 0 && !o->failed) {
        errno = 0;
        if (fwrite(o->buf, 1, o->n, o->f) != o->n) {
            o->failed = true;
            o->err_no = errno;
        }
    }
    o->n = 0;
}

/* Room for n more bytes (n <= SIM_NUMFMT_MAX <= block). */
static char *room(sim_out_t *o, size_t n)
{
    if (o->n + n > o->block) {
        flush(o);
    }
    return o->buf + o->n;
}

static sim_out_t *make(FILE *f, const char *name, bool own, bool ref)
{
    sim_out_t *o = malloc(sizeof *o);
    if (o == NULL) {
        return NULL;
    }
    o->f = f;
    o->own = own;
    o->ref = ref;
    o->failed = false;
    o->err_no = 0;
    o->n = 0;
    o->block = OUT_BUF;
    snprintf(o->name, sizeof o->name, "%s", name);
    return o;
}

sim_out_t *sim_out_open(const char *path, bool ref, char *err, size_t errlen)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        snprintf(err, errlen, "%s: cannot create: %s", path, strerror(errno));
        return NULL;
    }
    setvbuf(f, NULL, _IONBF, 0); /* the buffer is ours */
    sim_out_t *o = make(f, path, true, ref);
    if (o == NULL) {
        fclose(f);
        snprintf(err, errlen, "%s: out of memory", path);
    }
    return o;
}

sim_out_t *sim_out_wrap(FILE *f, const char *name, bool ref)
{
    return make(f, name, false, ref);
}

bool sim_out_close(sim_out_t *o, char *err, size_t errlen)
{
    if (o == NULL) {
        return true;
    }
    flush(o);
    errno = 0;
    bool failed = o->failed || ferror(o->f) != 0;
    int e = o->err_no;
    if (o->own) {
        if (fclose(o->f) != 0) {
            failed = true;
        }
    } else if (fflush(o->f) != 0) {
        failed = true;
    }
    if (e == 0) {
        e = errno;
    }
    if (failed) {
        snprintf(err, errlen, "cannot write %s: %s", o->name, e != 0 ? strerror(e) : "write error");
    }
    free(o);
    return !failed;
}

void sim_out_set_block(sim_out_t *o, size_t bytes)
{
    o->block = bytes < 1024u ? 1024u : (bytes > OUT_BUF ? OUT_BUF : bytes);
}

bool sim_out_ok(const sim_out_t *o)
{
    return !o->failed;
}

void sim_out_str(sim_out_t *o, const char *s)
{
    size_t n = strlen(s);
    if (n > OUT_BUF) {
        flush(o);
        if (!o->failed && fwrite(s, 1, n, o->f) != n) {
            o->failed = true;
            o->err_no = errno;
        }
        return;
    }
    memcpy(room(o, n), s, n);
    o->n += n;
}

void sim_out_chr(sim_out_t *o, char c)
{
    *room(o, 1) = c;
    o->n++;
}

void sim_out_int(sim_out_t *o, long v)
{
    char *p = room(o, 24);
    unsigned long m = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
    size_t k = 0;
    if (v < 0) {
        p[k++] = '-';
    }
    o->n += k + sim_fmt_uint(p + k, (uint64_t)m); /* two digits at a time (numfmt.c) */
}

void sim_out_hex(sim_out_t *o, unsigned v, unsigned width)
{
    static const char hex[] = "0123456789ABCDEF";
    char *p = room(o, 8);
    unsigned w = width < 1u ? 1u : (width > 8u ? 8u : width);
    for (unsigned i = w; i > 0; --i) {
        p[i - 1] = hex[v & 0xFu];
        v >>= 4;
    }
    o->n += w;
}

void sim_out_hex_bytes(sim_out_t *o, const unsigned char *b, unsigned n)
{
    static const char hex[] = "0123456789ABCDEF";
    unsigned m = n > 64u ? 64u : n;
    char *p = room(o, 2u * m);
    for (unsigned i = 0; i < m; ++i) {
        p[2u * i] = hex[b[i] >> 4];
        p[2u * i + 1u] = hex[b[i] & 0xFu];
    }
    o->n += 2u * m;
}

void sim_out_fixed(sim_out_t *o, double x, unsigned dec)
{
    char *p = room(o, SIM_NUMFMT_MAX);
    o->n += o->ref ? (size_t)snprintf(p, SIM_NUMFMT_MAX, "%.*f", (int)dec, x)
                   : sim_fmt_fixed(p, x, dec);
}

void sim_out_exp(sim_out_t *o, double x, unsigned dec)
{
    char *p = room(o, SIM_NUMFMT_MAX);
    o->n +=
        o->ref ? (size_t)snprintf(p, SIM_NUMFMT_MAX, "%.*e", (int)dec, x) : sim_fmt_exp(p, x, dec);
}

void sim_out_gen(sim_out_t *o, double x, unsigned prec)
{
    char *p = room(o, SIM_NUMFMT_MAX);
    o->n += o->ref ? (size_t)snprintf(p, SIM_NUMFMT_MAX, "%.*g", (int)prec, x)
                   : sim_fmt_gen(p, x, prec);
}
