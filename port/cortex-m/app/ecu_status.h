/* Mapping of the library's results onto the status messages of the bus contract. */
#ifndef RATTLE_ECU_STATUS_H
#define RATTLE_ECU_STATUS_H

#include <stdbool.h>

#include "rattle/codec.h"
#include "rattle/estimator.h"
#include "rattle/report.h"

/* RattleStatus_<pair> from one report; inputs_fresh = false clears every validity bit. */
void rattle_ecu_rattle_msg(const rattle_report_t *rep, uint8_t pair, bool inputs_fresh,
                           rattle_msg_rattle_status_t *m);

/* EstimatorStatus from the estimator output; speed_fresh = false clears every validity bit. */
void rattle_ecu_est_msg(const rattle_est_out_t *out, bool speed_fresh,
                        rattle_msg_estimator_status_t *m);

#endif /* RATTLE_ECU_STATUS_H */
