/* rattle umbrella header: every public header of the portable core. */
#ifndef RATTLE_RATTLE_H
#define RATTLE_RATTLE_H

#include "rattle/calib.h"
#include "rattle/can.h"
#include "rattle/codec.h"
#include "rattle/drag.h"
#include "rattle/e2e.h"
#include "rattle/error.h"
#include "rattle/estimator.h"
#include "rattle/fix.h"
#include "rattle/gear.h"
#include "rattle/impact.h"
#include "rattle/monitor.h"
#include "rattle/params.h"
#include "rattle/report.h"

#endif /* RATTLE_RATTLE_H */
