/* The rattle ECU application (see ecu_app.h). */
#include "ecu_app.h"

#include <stddef.h>

rattle_err_t rattle_ecu_init(rattle_node_t *node, const rattle_calib_t *calib,
                             rattle_node_send_fn send, void *send_ctx, rattle_diag_t *diag)
{
    if (calib == NULL) {
        return RATTLE_ERR_NULL;
    }
    rattle_err_t e = rattle_calib_verify(calib, diag);
    if (e != RATTLE_OK) {
        return e;
    }
    rattle_node_config_t cfg;
    rattle_node_default_config(&cfg); /* the contract's periods and timeouts */
    cfg.send = send;
    cfg.send_ctx = send_ctx;
    cfg.publish = false;                                 /* the ECU only sends its messages */
    const rattle_monitor_config_t mc = {.calib = calib}; /* est, oil and pairs from the image */
    return rattle_node_init(node, &cfg, &mc, calib->n_pairs, diag);
}
