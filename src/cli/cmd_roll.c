/* SPDX-License-Identifier: MIT */
/* kcsteer roll (being written). */
#include <stdio.h>

#include "cli.h"

int cmd_roll(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "kcsteer roll: not available yet\n");
    return EXIT_INTERNAL;
}
