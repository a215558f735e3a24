/* SPDX-License-Identifier: MIT */
/* kcsteer: oncentre (being written). */
#ifndef KCSTEER_ONCENTRE_H
#define KCSTEER_ONCENTRE_H
#include "common.h"
#endif
