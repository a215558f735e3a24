/* SPDX-License-Identifier: MIT */
/* kcsteer: messages through the caller's messenger (include/kcsteer/message.h). */
#include <stdarg.h>
#include <stdio.h>

#include <kcsteer/message.h>

void kcs_message(const kcs_messenger *m, const char *fmt, ...)
{
    if (!m || !m->fn)
        return;
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    m->fn(m->cookie, buf);
}
