/* SPDX-License-Identifier: MIT */
/* kcsteer: steady (being written). */
#include <kcsteer/steady.h>
typedef int kcs_steady_unused;
