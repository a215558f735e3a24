/* SPDX-License-Identifier: MIT */
/* kcsteer: shared definitions: export macro, version, physical constants. */
#ifndef KCSTEER_COMMON_H
#define KCSTEER_COMMON_H

#if defined(__GNUC__)
#define KCS_API __attribute__((visibility("default")))
#else
#define KCS_API
#endif

#define KCS_VERSION_MAJOR 0
#define KCS_VERSION_MINOR 1
#define KCS_VERSION_PATCH 0
#define KCS_VERSION_STRING "0.1.0"

/** Standard gravitational acceleration (m/s^2); the `g` of every deg/g. */
#define KCS_G_MPS2 9.80665

/** Degrees per radian (exact 180/pi, not 57.3). */
#define KCS_DEG_PER_RAD 57.29577951308232

#endif /* KCSTEER_COMMON_H */
