/* rattle: the front door for integrators. Everything an ECU or a host tool needs to run the
 * product: the bus node (frames in, status frames out), the monitor it drives, the codec of the
 * bus contract, the calibration image, the edge-timestamp input and the one error enum.
 *
 *   rattle/error.h    rattle_err_t, rattle_diag_t, RATTLE_CHECKRETURN
 *   rattle/can.h      rattle_can_frame_t
 *   rattle/calib.h    the sealed calibration image: build (host), verify (target)
 *   rattle/monitor.h  estimator + per-pair severity, one update per 100 ms
 *   rattle/node.h     the bus node: routing, E2E, staleness, the 100 ms / 1 s tasks
 *   rattle/codec.h    encode / decode of every message of can-dbc/rattle.dbc
 *   rattle/edge.h     speed from a toothed wheel's edge timestamps
 *
 * rattle/advanced/ holds the building blocks under these (fixed-point primitives, estimator,
 * drag, gear coefficients, impact models, per-pair report, E2E, sequence tracker): stable and
 * documented, for tools and tests that use one part alone; an integrator does not need them. */
#ifndef RATTLE_RATTLE_H
#define RATTLE_RATTLE_H

#include "rattle/calib.h"
#include "rattle/can.h"
#include "rattle/codec.h"
#include "rattle/edge.h"
#include "rattle/error.h"
#include "rattle/monitor.h"
#include "rattle/node.h"

#endif /* RATTLE_RATTLE_H */
