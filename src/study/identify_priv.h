/* SPDX-License-Identifier: MIT */
/* kcsteer internal: a vehicle test read into SI channels (identify.c), fitted by identify_fit.c. */
#ifndef KCS_IDENTIFY_PRIV_H
#define KCS_IDENTIFY_PRIV_H

#include <stddef.h>

#include <kcsteer/identify.h>

enum {
    KCS_CH_TIME = 0,
    KCS_CH_SPEED,
    KCS_CH_SWA,
    KCS_CH_YAW_RATE,
    KCS_CH_LAT_ACC,
    KCS_CH_SIDESLIP,
    KCS_CH_COUNT
};

#define KCS_TEST_MAX_COLUMNS 256

typedef struct kcs_test_data {
    kcs_test_method method;       ///< from `# method:`, or UNKNOWN
    double wheelbase_m, cg_to_rear_axle_m, steering_ratio; ///< NaN when not in the file
    double sensor_ahead_m;        ///< sideslip sensor ahead of the CG (0 = at the CG)
    size_t meta_line[4];          ///< line of each metadata value (0 = absent)
    size_t header_line;
    size_t columns;
    int column[KCS_CH_COUNT];     ///< header cell of each channel, -1 = absent
    size_t column_col[KCS_CH_COUNT]; ///< its byte column in the header line
    double scale[KCS_CH_COUNT];   ///< SI per file unit
    const char *unit_name[KCS_CH_COUNT];
    size_t n, cap;
    double *x[KCS_CH_COUNT];      ///< [n] SI values per channel (0 where absent)
    size_t *line;                 ///< [n] file line of each row
} kcs_test_data;

int kcs_identify__read(kcs_test_data *t, const char *buf, size_t len, const char *file,
                       kcs_error *err);
void kcs_identify__data_dispose(kcs_test_data *t);
/** Filter, select the quasi-steady samples and fit (identify_fit.c). */
int kcs_identify__fit(kcs_identify_result *out, const kcs_test_data *t,
                      const kcs_identify_options *o, const char *file, kcs_error *err);

#endif
