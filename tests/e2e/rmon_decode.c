/* rmon-decode: decode rattlemon's output frames from a candump -L log through the lib codec
 * (the DBC's C implementation) and print each status update in rattlemon's own --json layout
 * ({"est":{...},"pairs":[...]}), so a test can compare what went over the bus with what
 * rattlemon printed. Every output frame is also checked with the E2E receiver state machine;
 * the last line is {"type":"decode_summary",...} with the frame and E2E error counts.
 * Usage: rmon-decode -c GEARBOX.ini LOG */
#include <stdio.h>
#include <string.h>

#include "rattle/codec.h"
#include "rattle_conf/gearbox.h"
#include "rmon_out.h"
#include "rmon_replay.h"

int main(int argc, char **argv)
{
    if (argc != 4 || strcmp(argv[1], "-c") != 0) {
        fprintf(stderr, "usage: rmon-decode -c GEARBOX.ini LOG\n");
        return 2;
    }
    static rattle_conf_gearbox_t conf;
    char err[512];
    if (rattle_conf_load(argv[2], &conf, err, sizeof(err)) != RATTLE_OK) {
        fprintf(stderr, "rmon-decode: %s\n", err);
        return 2;
    }
    char names[RATTLE_CODEC_PAIRS][RATTLE_CONF_NAME_LEN];
    memset(names, 0, sizeof(names));
    for (unsigned i = 0; i < conf.n_pairs && i < RATTLE_CODEC_PAIRS; i++) {
        snprintf(names[i], sizeof(names[i]), "%s", conf.pairs[i].name);
    }
    unsigned n_pairs = conf.n_pairs;
    rmon_replay_t rp;
    if (rmon_replay_open(&rp, argv[3], err, sizeof(err)) != 0) {
        fprintf(stderr, "rmon-decode: %s\n", err);
        return 2;
    }
    rattle_codec_rx_t rx;
    if (rattle_codec_rx_init(&rx) != RATTLE_OK) {
        fprintf(stderr, "rmon-decode: codec receiver init failed\n");
        return 2;
    }
    unsigned long frames = 0, e2e_errors = 0, updates = 0, incomplete = 0, diag = 0;
    rattle_msg_estimator_status_t est;
    rattle_msg_rattle_status_t pairs[RATTLE_CODEC_PAIRS];
    unsigned have = 0; /* 0: no update open; else 1 + pairs collected */
    for (;;) {
        rmon_replay_rec_t r;
        int rc = rmon_replay_next(&rp, &r, err, sizeof(err));
        if (rc == 0) {
            break;
        }
        if (rc < 0 || r.kind != RMON_CAN_RX_FRAME) {
            continue;
        }
        uint32_t id = r.frame.id;
        bool ours = id == RATTLE_CAN_ID_ESTIMATOR_STATUS || id == RATTLE_CAN_ID_DIAGNOSTICS ||
                    (id >= RATTLE_CAN_ID_RATTLE_STATUS_BASE &&
                     id < RATTLE_CAN_ID_RATTLE_STATUS_BASE + RATTLE_CODEC_PAIRS);
        if (!ours) {
            continue;
        }
        frames++;
        rattle_codec_msg_t m;
        if (rattle_codec_decode(&rx, &r.frame, &m) != RATTLE_OK) {
            e2e_errors++;
            continue;
        }
        if (m.e2e != RATTLE_E2E_P2_OK && m.e2e != RATTLE_E2E_P2_INITIAL) {
            e2e_errors++; /* rattlemon's own counters must advance by exactly one */
        }
        if (id == RATTLE_CAN_ID_DIAGNOSTICS) {
            diag++;
            continue;
        }
        if (id == RATTLE_CAN_ID_ESTIMATOR_STATUS) {
            if (have != 0u) {
                incomplete++;
            }
            est = m.u.estimator_status;
            have = 1;
            continue;
        }
        unsigned i = id - RATTLE_CAN_ID_RATTLE_STATUS_BASE;
        if (have != 1u + i) {
            incomplete++;
            have = 0;
            continue;
        }
        pairs[i] = m.u.rattle_status;
        have++;
        if (have == 1u + n_pairs) {
            fputs("{\"type\":\"decoded\",", stdout);
            rmon_json_wire(stdout, &est, pairs, n_pairs, names);
            fputs("}\n", stdout);
            updates++;
            have = 0;
        }
    }
    rmon_replay_close(&rp);
    printf("{\"type\":\"decode_summary\",\"frames\":%lu,\"updates\":%lu,\"diagnostics\":%lu,"
           "\"e2e_errors\":%lu,\"incomplete\":%lu}\n",
           frames, updates, diag, e2e_errors, incomplete);
    return 0;
}
