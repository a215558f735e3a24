/* SPDX-License-Identifier: MIT */
/* kcsteer: messages through the caller's messenger (include/kcsteer/message.h). */
#include <stdarg.h>
#include <stdio.h>

#include <kcsteer/message.h>

#include "base.h"

void kcs_message(const kcs_messenger *m, const char *fmt, ...)
{
    if (!m || !m->fn)
        return;
    char buf[1024];
    KCS_FORMAT_ARGS(buf, sizeof buf, fmt);
    m->fn(m->cookie, buf);
}
