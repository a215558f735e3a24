/* SPDX-License-Identifier: MIT */
/* kcsteer: steady (being written). */
#ifndef KCSTEER_STEADY_H
#define KCSTEER_STEADY_H
#include "common.h"
#endif
