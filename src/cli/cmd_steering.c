/* SPDX-License-Identifier: MIT */
/* kcsteer steering (being written). */
#include <stdio.h>

#include "cli.h"

int cmd_steering(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "kcsteer steering: not available yet\n");
    return EXIT_INTERNAL;
}
