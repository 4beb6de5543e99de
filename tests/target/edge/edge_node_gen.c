/* Host program, run at build time: the edge-fed ECU application (port/cortex-m/app/ecu_edges.c,
 * the host build of lib) over the recorded edge stream, with the calibration of the Table 1
 * replay (replay_calib); writes every frame it sends and its end counters to the expected file
 * that target.edge.node compares the Cortex-M4 image's output with.
 * usage: edge_node_gen <edge_node_expected.txt>
 * Exits non-zero if a call failed or the run sent no EstimatorStatus with a valid delta_omega:
 * the comparison would then prove less than it claims. */
#include <stdio.h>
#include <string.h>

#include "edge_node_play.h"
#include "replay_table.h"

static enp_t play;
static unsigned long valid_dw;

static void capture(void *ctx, uint32_t count)
{
    enp_t *p = ctx;
    (void)rattle_edge_capture(&p->ring, count);
}

static void put(void *ctx, const char *line)
{
    /* EstimatorStatus (0x3B0): a valid delta_omega once the edge input publishes */
    if (strncmp(line, "node ", 5) == 0 && strstr(line, " 3B0#") != NULL) {
        rattle_est_out_t o;
        valid_dw += rattle_edge_get(&play.edge, &o) == RATTLE_OK;
    }
    fputs(line, (FILE *)ctx);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: edge_node_gen <edge_node_expected.txt>\n");
        return 2;
    }
    FILE *x = fopen(argv[1], "w");
    if (x == NULL) {
        fprintf(stderr, "edge_node_gen: cannot write %s\n", argv[1]);
        return 1;
    }
    play.capture = capture;
    play.capture_ctx = &play;
    play.put = put;
    play.put_ctx = x;
    rattle_diag_t d;
    const rattle_err_t e = enp_init(&play, &replay_calib, &d);
    if (e != RATTLE_OK) {
        fprintf(stderr, "edge_node_gen: ECU init: %s (field %s)\n", rattle_err_str(e),
                rattle_field_str(d.field));
        return 1;
    }
    const uint32_t errors = enp_play(&play, es_records, es_record_count);
    fprintf(stderr,
            "edge_node_gen: %u frames, %lu EstimatorStatus while the edge input is valid, "
            "%u failed calls\n",
            (unsigned)play.frames, valid_dw, (unsigned)errors);
    const int closed = fclose(x) == 0;
    return (closed && errors == 0u && valid_dw >= 10u) ? 0 : 1;
}
