/* SPDX-License-Identifier: MIT */
/* kcsteer: the umbrella header — includes the whole public API. */
#ifndef KCSTEER_KCSTEER_H
#define KCSTEER_KCSTEER_H

#include "common.h"
#include "error.h"
#include "fileio.h"
#include "units.h"
#include "curve.h"
#include "design.h"
#include "design_write.h"
#include "design_splice.h"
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
#include "target_grid.h"
#include "sensitivity.h"
#include "compare.h"
#include "explore.h"
#include "report.h"

#endif
