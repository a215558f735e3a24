/* SPDX-License-Identifier: MIT */
/* kcsteer: oncentre (being written). */
#include <kcsteer/oncentre.h>
typedef int kcs_oncentre_unused;
