/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: messages from the library (progress lines, the derivative checker's report).
 * The library does not print: a caller that wants the messages gives a messenger (a
 * function and its cookie, as dav1d's logger) in the options of a long run; without
 * one they are dropped. The kcsteer command prints them to stderr as they come.
 */
#ifndef KCSTEER_MESSAGE_H
#define KCSTEER_MESSAGE_H

#include "common.h"

/**
 * Receives one message piece: @p text is what a terminal would be sent, as formatted (a
 * progress line may start with '\r' and end without a newline, to be overwritten).
 */
typedef void (*kcs_message_fn)(void *cookie, const char *text);

/** A message callback and its cookie; {NULL, NULL} drops every message. */
typedef struct kcs_messenger {
    kcs_message_fn fn;
    void *cookie;
} kcs_messenger;

/** Format a message and hand it to @p m (NULL, or no function: dropped). */
KCS_API void kcs_message(const kcs_messenger *m, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif /* KCSTEER_MESSAGE_H */
