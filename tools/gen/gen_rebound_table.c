/* Generates lib/src/impact_rebound_table.c: the rebound model's tables (docs/physics.md),
 * computed with the double reference (ref/ref_rebound.c).
 *
 *   ratio[k][z][b][r] = u_rebound / u_paper (UQ4.12), u_paper = sqrt(2 (1 - rho) beta) the
 *   paper's impact speed in units of V (a scale continuous across the single/double-sided
 *   boundary, where the kinematic u jumps), press = F / A at the dominant impact (Q1.14) and
 *   side = mean flank sign (Q1.6) of the finite-contact orbit started as the plant starts
 *   (rattle_ref_rebound_nd_contact) on the grid of impact_rebound_table.h:
 *   sqrt(rho) = r / 10 (r = 0 .. 9), 0.95, 0.975 and sqrt(0.99) (r = 10 .. 12), log2 beta = -9 + b
 * / 2 (b = 0 .. 22), zeta = 0.01 + 0.019 z (z = 0 .. 10), log2 kappa = 2 + k (k = 0 .. 8), kappa =
 * omega_n / Omega; window[j][0..4] = c0 .. c4 of W^2 (Q3.28) at zeta = 0.01 + 0.005 j (j = 0 ..
 * 38); uncertain = one bit per CELL (the OR of its 16 corner nodes' "irregular orbit", cv >
 * RATTLE_REF_REBOUND_CV_UNCERTAIN, precomputed so that the lookup reads one bit): cell
 * (k, z, b, r) is bit r of the 16-bit row [k][z][b].
 *
 * Usage: gen_rebound_table [--jobs N] [--raw-out RAW] > lib/src/impact_rebound_table.c
 *        (all nodes, ~20 min of 2 cores: N forked workers share the (kappa, zeta) slices; RAW
 *        keeps the orbits' unquantized results)
 *        gen_rebound_table --raw-in RAW > FILE   (the same tables from RAW without recomputing:
 *        for studies of the formats)
 *        gen_rebound_table --check FILE --slice K Z [--slice K Z ...] --out OUT
 *        (recomputes only the (kappa, zeta) slices named, takes every other node from FILE and
 *        writes OUT, which must then equal FILE byte for byte: the ctest rebound_table_regen).
 * stderr: progress, and a summary (clamped values, irregular orbits, the ratio's range). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rattle_ref/ref_rebound.h"

#define NR     RATTLE_REF_REBOUND_NR
#define NB     RATTLE_REF_REBOUND_NB
#define NZ     RATTLE_REF_REBOUND_NZ
#define NK     RATTLE_REF_REBOUND_NK
#define NW     39
#define NSLICE (NK * NZ)
#define PLANE  (NB * NR)
#define NTAB   3
#define NCELL  ((NK - 1) * (NZ - 1) * (NB - 1) * (NR - 1))
#define NROW   ((NK - 1) * (NZ - 1) * (NB - 1)) /* 16-bit rows of cell bits, bit r */

static long tab[NTAB][NK][NZ][NB][NR]; /* ratio, press, side */

/* The orbit's raw results at one node, before quantization. */
typedef struct node_raw {
    double u;     /* mean dominant impact speed / V of the orbit */
    double f;     /* F / A at the dominant impact */
    double side;  /* mean flank sign */
    double cv;    /* period-to-period spread of the dominant speed */
    double scale; /* the continuous scale u_paper = sqrt(2 (1 - rho) beta) */
} node_raw_t;

static node_raw_t raw[NK][NZ][NB][NR];
/* 1 if the node's orbit is irregular (cv > RATTLE_REF_REBOUND_CV_UNCERTAIN); with --check, the
 * nodes not recomputed hold the largest set consistent with the committed cell bits */
static unsigned char irregular[NK][NZ][NB][NR];
static unsigned cellbits[NK - 1][NZ - 1][NB - 1]; /* the uncertain cells: bit r of [k][z][b] */

static double node_rho(int r)
{
    /* sqrt(rho) = r / 10 up to 0.9, then 0.95, 0.975 and sqrt(0.99): dense towards the
     * threshold, where the single/double-sided boundary crosses the cells */
    static const double t_high[2] = {0.95, 0.975};
    double rho = (double)(r * r) / 100.0;
    if (r == NR - 1) {
        rho = 0.99;
    } else if (r >= 10) {
        rho = t_high[r - 10] * t_high[r - 10];
    }
    return (rho < 1e-6) ? 1e-6 : rho;
}

static double node_beta(int b)
{
    return pow(2.0, -9.0 + 0.5 * b);
}

static long quant(double x, double lo, double hi, double scale, long *clamped)
{
    if (x < lo || x > hi) {
        (*clamped)++;
    }
    x = fmin(fmax(x, lo), hi);
    return lround(x * scale);
}

/* One (kappa, zeta) slice: the orbit at PLANE nodes into v[b][r]. */
static void gen_slice(int k, int z, node_raw_t v[NB][NR])
{
    double zeta = 0.01 + 0.019 * z;
    double kappa = pow(2.0, 2.0 + k);
    for (int b = 0; b < NB; b++) {
        double beta = node_beta(b);
        for (int r = 0; r < NR; r++) {
            double rho = node_rho(r);
            rattle_ref_rebound_nd_t nd;
            rattle_ref_rebound_nd_contact(rho, beta, zeta, kappa, RATTLE_REF_REBOUND_SETTLE,
                                          RATTLE_REF_REBOUND_PERIODS, &nd);
            v[b][r].u = nd.u;
            v[b][r].f = nd.f;
            v[b][r].side = nd.side;
            v[b][r].cv = nd.cv;
            v[b][r].scale = sqrt(2.0 * (1.0 - rho) * beta);
        }
    }
}

/* Quantize one slice's raw nodes into the tables: ratio = u / scale (UQ4.12), press (Q1.14),
 * side (Q1.6). Counts the values clamped to a format's range. */
static void store_slice(int s, const node_raw_t v[NB][NR], long *clamped)
{
    int k = s / NZ;
    int z = s % NZ;
    for (int b = 0; b < NB; b++) {
        for (int r = 0; r < NR; r++) {
            const node_raw_t *n = &v[b][r];
            raw[k][z][b][r] = *n;
            double rt = (n->u > 0.0) ? n->u / n->scale : 1.0;
            tab[0][k][z][b][r] = quant(rt, 1.0 / 4096.0, 15.999, 4096.0, clamped);
            tab[1][k][z][b][r] = quant(n->f, -1.99, 1.99, 16384.0, clamped);
            tab[2][k][z][b][r] = quant(n->side, -1.0, 1.0, 64.0, clamped);
            irregular[k][z][b][r] = n->cv > RATTLE_REF_REBOUND_CV_UNCERTAIN;
        }
    }
}

/* 1 if any of the 16 corner nodes of cell (k, z, b, r) is irregular. */
static int cell_or(int k, int z, int b, int r)
{
    int any = 0;
    for (int c = 0; c < 16; c++) {
        any |= irregular[k + (c & 1)][z + ((c >> 1) & 1)][b + ((c >> 2) & 1)][r + ((c >> 3) & 1)];
    }
    return any;
}

static int cell_bit(const int c[4])
{
    return (int)((cellbits[c[0]][c[1]][c[2]] >> c[3]) & 1u);
}

/* The cell bits from the node flags; returns the number of uncertain cells. */
static long cells_from_nodes(void)
{
    long n = 0;
    memset(cellbits, 0, sizeof cellbits);
    for (int k = 0; k < NK - 1; k++) {
        for (int z = 0; z < NZ - 1; z++) {
            for (int b = 0; b < NB - 1; b++) {
                for (int r = 0; r < NR - 1; r++) {
                    if (cell_or(k, z, b, r)) {
                        cellbits[k][z][b] |= 1u << r;
                        n++;
                    }
                }
            }
        }
    }
    return n;
}

/* --check: the node flags from committed cell bits, the largest set consistent with them (a node
 * is taken as irregular iff every cell it is a corner of is uncertain). The OR over a cell's
 * corners of this set gives the committed bits back exactly; replacing the recomputed slices'
 * nodes by their true flags then reproduces the committed bits only if those slices' flags agree
 * with them (a cell uncertain only through a recomputed node that is now regular, or a
 * recomputed irregular node in a cell committed as certain, changes the file). */
static void nodes_from_cells(void)
{
    for (int k = 0; k < NK; k++) {
        for (int z = 0; z < NZ; z++) {
            for (int b = 0; b < NB; b++) {
                for (int r = 0; r < NR; r++) {
                    int all = 1;
                    for (int c = 0; c < 16; c++) {
                        const int cc[4] = {k - (c & 1), z - ((c >> 1) & 1), b - ((c >> 2) & 1),
                                           r - ((c >> 3) & 1)};
                        if (cc[0] >= 0 && cc[0] < NK - 1 && cc[1] >= 0 && cc[1] < NZ - 1 &&
                            cc[2] >= 0 && cc[2] < NB - 1 && cc[3] >= 0 && cc[3] < NR - 1) {
                            all &= cell_bit(cc);
                        }
                    }
                    irregular[k][z][b][r] = (unsigned char)all;
                }
            }
        }
    }
}

/* Summary of the generated nodes on stderr: clamped values, irregular orbits (cv > 2 % and cv
 * > RATTLE_REF_REBOUND_CV_UNCERTAIN), the range of the ratio. */
static void summary(const int *list, int n, long clamped)
{
    long irr2 = 0;
    long irr = 0;
    double lo = HUGE_VAL;
    double hi = 0.0;
    for (int i = 0; i < n; i++) {
        for (int b = 0; b < NB; b++) {
            for (int r = 0; r < NR; r++) {
                const node_raw_t *v = &raw[list[i] / NZ][list[i] % NZ][b][r];
                irr2 += v->cv > 0.02;
                irr += v->cv > RATTLE_REF_REBOUND_CV_UNCERTAIN;
                if (v->u > 0.0) {
                    lo = fmin(lo, v->u / v->scale);
                    hi = fmax(hi, v->u / v->scale);
                }
            }
        }
    }
    fprintf(stderr,
            "gen_rebound_table: %d node(s): %ld value(s) clamped to their format's range, %ld "
            "irregular orbit(s) (cv > 2 %%), %ld with cv > %.2f, ratio u / u_paper %.4f .. %.4f\n",
            n * PLANE, clamped, irr2, irr, RATTLE_REF_REBOUND_CV_UNCERTAIN, lo, hi);
}

/* All slices (or the listed ones) with `jobs` forked workers sending whole slices back. */
static int gen_slices(const int *list, int n, int jobs)
{
    int fds[16][2];
    pid_t pid[16];
    for (int j = 0; j < jobs; j++) {
        if (pipe(fds[j]) != 0 || (pid[j] = fork()) < 0) {
            perror("gen_rebound_table");
            return 1;
        }
        if (pid[j] == 0) {
            close(fds[j][0]);
            for (int i = j; i < n; i += jobs) {
                static node_raw_t v[NB][NR];
                gen_slice(list[i] / NZ, list[i] % NZ, v);
                if (write(fds[j][1], v, sizeof v) != (ssize_t)sizeof v) {
                    _exit(1);
                }
            }
            _exit(0);
        }
        close(fds[j][1]);
    }
    int rc = 0;
    long clamped = 0;
    for (int i = 0; i < n && rc == 0; i++) {
        static node_raw_t v[NB][NR];
        size_t got = 0;
        while (got < sizeof v) {
            ssize_t g = read(fds[i % jobs][0], (char *)v + got, sizeof v - got);
            if (g <= 0) {
                fprintf(stderr, "gen_rebound_table: a worker stopped early\n");
                rc = 1;
                break;
            }
            got += (size_t)g;
        }
        if (rc == 0) {
            store_slice(list[i], v, &clamped);
            fprintf(stderr, "slice kappa 2^%d zeta %.3f done (%d of %d)\n", 2 + list[i] / NZ,
                    0.01 + 0.019 * (list[i] % NZ), i + 1, n);
        }
    }
    for (int j = 0; j < jobs; j++) {
        int st = 0;
        close(fds[j][0]);
        waitpid(pid[j], &st, 0);
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
            rc = 1;
        }
    }
    if (rc == 0) {
        summary(list, n, clamped);
    }
    return rc;
}

static void emit(FILE *f)
{
    /* the generator's layout is kept as it is (clang-format off): the committed file equals the
     * generator's output byte for byte (ctest rebound_table_regen) */
    fprintf(f, "/* clang-format off */\n"
               "/* Generated by tools/gen/gen_rebound_table.c from the double reference: do not "
               "edit.\n * Grid and formats: impact_rebound_table.h. */\n"
               "#include \"impact_rebound_table.h\"\n\n");
    static const char *names[NTAB] = {"rattle_rebound_ratio", "rattle_rebound_press",
                                      "rattle_rebound_side"};
    static const char *types[NTAB] = {"uint16_t", "int16_t", "int8_t"};
    for (int t = 0; t < NTAB; t++) {
        fprintf(f,
                "const %s %s[RATTLE_REBOUND_NK][RATTLE_REBOUND_NZ][RATTLE_REBOUND_NB]"
                "[RATTLE_REBOUND_NR] = {\n",
                types[t], names[t]);
        for (int k = 0; k < NK; k++) {
            fprintf(f, "    {\n");
            for (int z = 0; z < NZ; z++) {
                fprintf(f, "        {\n");
                for (int b = 0; b < NB; b++) {
                    fprintf(f, "            {");
                    for (int r = 0; r < NR; r++) {
                        fprintf(f, "%ld%s", tab[t][k][z][b][r], (r + 1 < NR) ? ", " : "");
                    }
                    fprintf(f, "},\n");
                }
                fprintf(f, "        },\n");
            }
            fprintf(f, "    },\n");
        }
        fprintf(f, "};\n\n");
    }
    fprintf(f,
            "const uint16_t rattle_rebound_uncertain[RATTLE_REBOUND_NK - 1u][RATTLE_REBOUND_NZ - "
            "1u][RATTLE_REBOUND_NB - 1u] = {\n");
    for (int k = 0; k < NK - 1; k++) {
        fprintf(f, "    {\n");
        for (int z = 0; z < NZ - 1; z++) {
            fprintf(f, "        {");
            for (int b = 0; b < NB - 1; b++) {
                fprintf(f, "%u%s", cellbits[k][z][b], (b + 2 < NB) ? ", " : "");
            }
            fprintf(f, "},\n");
        }
        fprintf(f, "    },\n");
    }
    fprintf(f, "};\n\n");
    fprintf(f, "const int32_t rattle_rebound_window[RATTLE_REBOUND_NW][5] = {\n");
    for (int j = 0; j < NW; j++) {
        double c[5];
        rattle_ref_window_coef(0.01 + 0.005 * j, c);
        fprintf(f, "    {%ld, %ld, %ld, %ld, %ld},\n", lround(c[0] * 268435456.0),
                lround(c[1] * 268435456.0), lround(c[2] * 268435456.0), lround(c[3] * 268435456.0),
                lround(c[4] * 268435456.0));
    }
    fprintf(f, "};\n/* clang-format on */\n");
}

/* The integers of the table that starts at the next "= {" after *p, up to its "};", into dst
 * (expected values; *p moves past the table). Returns the count read, -1 if no table follows. */
static long load_table(const char **p, long *dst, long expected)
{
    const char *q = strstr(*p, "= {");
    if (q == NULL) {
        return -1;
    }
    q += 3;
    long cnt = 0;
    while (*q != '\0' && !(q[0] == '}' && q[1] == ';')) {
        if (*q == '-' || (*q >= '0' && *q <= '9')) {
            char *end;
            long v = strtol(q, &end, 10);
            if (cnt < expected) {
                dst[cnt] = v;
            }
            cnt++;
            q = end;
        } else {
            q++;
        }
    }
    *p = q;
    return cnt;
}

/* Read the node values of the three tables and the cell bits from a committed file, in order;
 * the node flags are then the largest set consistent with the cell bits (nodes_from_cells). */
static int load(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "gen_rebound_table: cannot open %s\n", path);
        return 1;
    }
    static char buf[1 << 21];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    const char *p = buf;
    static long rows[NROW];
    for (int t = 0; t <= NTAB; t++) {
        const long expected = (t < NTAB) ? (long)NSLICE * PLANE : (long)NROW;
        const long cnt = load_table(&p, (t < NTAB) ? &tab[t][0][0][0][0] : rows, expected);
        if (cnt != expected) {
            fprintf(stderr, "gen_rebound_table: %s: table %d has %ld values, %ld expected\n", path,
                    t, cnt, expected);
            return 1;
        }
    }
    for (int i = 0; i < NROW; i++) {
        if (rows[i] < 0 || rows[i] >= (1L << (NR - 1))) {
            fprintf(stderr, "gen_rebound_table: %s: cell row %d = %ld out of range\n", path, i,
                    rows[i]);
            return 1;
        }
        (&cellbits[0][0][0])[i] = (unsigned)rows[i];
    }
    nodes_from_cells();
    return 0;
}

/* The raw node results (node_raw_t, host byte order) written to or read from `path`: a study aid
 * (other quantizations of the same orbits without recomputing them), not a committed artefact. */
static int raw_io(const char *path, int write_it)
{
    FILE *f = fopen(path, write_it ? "wb" : "rb");
    size_t n = 0;
    if (f != NULL) {
        n = write_it ? fwrite(raw, sizeof raw, 1, f) : fread(raw, sizeof raw, 1, f);
        if (fclose(f) != 0) {
            n = 0;
        }
    }
    if (n != 1) {
        fprintf(stderr, "gen_rebound_table: cannot %s %s\n", write_it ? "write" : "read", path);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    int jobs = 1;
    const char *check = NULL;
    const char *out = NULL;
    const char *raw_in = NULL;
    const char *raw_out = NULL;
    int list[NSLICE];
    int n = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--jobs") == 0 && i + 1 < argc) {
            jobs = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--check") == 0 && i + 1 < argc) {
            check = argv[++i];
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--raw-out") == 0 && i + 1 < argc) {
            raw_out = argv[++i];
        } else if (strcmp(argv[i], "--raw-in") == 0 && i + 1 < argc) {
            raw_in = argv[++i];
        } else if (strcmp(argv[i], "--slice") == 0 && i + 2 < argc && n < NSLICE) {
            int k = atoi(argv[++i]);
            int z = atoi(argv[++i]);
            if (k < 0 || k >= NK || z < 0 || z >= NZ) {
                fprintf(stderr, "gen_rebound_table: --slice K Z with K < %d, Z < %d\n", NK, NZ);
                return 2;
            }
            list[n++] = k * NZ + z;
        } else {
            fprintf(stderr, "usage: gen_rebound_table [--jobs N] [--raw-out RAW] > FILE\n"
                            "       gen_rebound_table --raw-in RAW > FILE\n"
                            "       gen_rebound_table --check FILE --slice K Z ... --out OUT\n");
            return 2;
        }
    }
    if (jobs < 1 || jobs > 16) {
        fprintf(stderr, "gen_rebound_table: --jobs 1 .. 16\n");
        return 2;
    }
    if (check != NULL) {
        if (out == NULL || n == 0 || load(check) != 0) {
            fprintf(stderr, "gen_rebound_table: --check needs a readable FILE, --slice, --out\n");
            return 2;
        }
    } else {
        for (n = 0; n < NSLICE; n++) {
            list[n] = n;
        }
    }
    if (raw_in != NULL) {
        if (raw_io(raw_in, 0) != 0) {
            return 1;
        }
        long clamped = 0;
        for (n = 0; n < NSLICE; n++) {
            list[n] = n;
            store_slice(n, raw[n / NZ][n % NZ], &clamped);
        }
        summary(list, n, clamped);
    } else if (gen_slices(list, n, jobs) != 0) {
        return 1;
    }
    if (raw_out != NULL && raw_io(raw_out, 1) != 0) {
        return 1;
    }
    const long uncertain = cells_from_nodes();
    fprintf(stderr, "gen_rebound_table: %ld of %d cells uncertain (%.1f %%), %d B of cell bits\n",
            uncertain, NCELL, 100.0 * (double)uncertain / NCELL, (int)(2 * NROW));
    FILE *f = (out != NULL) ? fopen(out, "w") : stdout;
    if (f == NULL) {
        fprintf(stderr, "gen_rebound_table: cannot create %s\n", out);
        return 1;
    }
    emit(f);
    return (f != stdout && fclose(f) != 0) ? 1 : 0;
}
