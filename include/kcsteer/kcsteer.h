/* SPDX-License-Identifier: MIT */
/* kcsteer: the umbrella header — includes the whole public API. */
#ifndef KCSTEER_KCSTEER_H
#define KCSTEER_KCSTEER_H

#include "common.h"
#include "error.h"
#include "message.h"
#include "fileio.h"
#include "json.h"
#include "units.h"
#include "curve.h"
#include "tyre_mf.h"
#include "kcdata.h"
#include "design.h"
#include "design_write.h"
#include "roll.h"
#include "steering.h"
#include "steering_curves.h"
#include "bicycle.h"
#include "budget.h"
#include "reconcile.h"
#include "sweep.h"
#include "oncentre.h"
#include "optim.h"
#include "metrics.h"
#include "batch.h"
#include "spec.h"
#include "target.h"
#include "study.h"
#include "pool.h"
#include "sensitivity.h"
#include "compare.h"
#include "identify.h"
#include "explore.h"
#include "report.h"
#include "traction.h"

#endif
