/* SPDX-License-Identifier: MIT */
/*
 * Test driver of kcsteer/json.h: writes its arguments as JSON strings three ways, for
 * tests/json/json_escape.py to parse with Python's json module. The document is
 *   {"pretty": [ARGS...], "quoted": [ARGS...], "numbers": [...]}  (pretty layout)
 * followed by a second, compact document {"compact": [ARGS...] (rows), "numbers": [...]}.
 * "quoted" is built from kcs_json_quote() strings spliced in by hand. The driver itself
 * asserts what holds of every quoted string whatever its input: the length
 * kcs_json_quote() reports is the length it writes, the text is one JSON string (quotes at
 * both ends), and no control byte is left unescaped; it exits 1 naming the argument if not.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/json.h>

static const double numbers[] = {0.1, -0.0, 1e300, 123456789012345.0, 1.0 / 3.0};

static void write_numbers(kcs_json *j)
{
    kcs_json_key(j, "numbers");
    kcs_json_begin_array(j);
    for (size_t i = 0; i < sizeof numbers / sizeof numbers[0]; i++)
        kcs_json_num(j, numbers[i]);
    kcs_json_num(j, (double)NAN);
    kcs_json_num(j, (double)INFINITY);
    kcs_json_num(j, -(double)INFINITY);
    kcs_json_end_array(j);
}

/* A JSON object on stdout with @p flags, left open after its first member: @p key, the
 * arguments as strings (an array of rows in the compact layout). */
static void open_with_strings(kcs_json *j, unsigned flags, const char *key, int argc, char **argv)
{
    kcs_json_init(j, stdout, flags, 12);
    kcs_json_begin_object(j);
    kcs_json_key(j, key);
    if (flags == KCS_JSON_COMPACT)
        kcs_json_begin_array_rows(j);
    else
        kcs_json_begin_array(j);
    for (int i = 1; i < argc; i++)
        kcs_json_str(j, argv[i]);
    kcs_json_end_array(j);
}

int main(int argc, char **argv)
{
    kcs_json j;
    open_with_strings(&j, KCS_JSON_PRETTY, "pretty", argc, argv);
    kcs_json_end_object(&j);
    kcs_json_finish(&j);

    fputs("{\"quoted\": [", stdout);
    for (int i = 1; i < argc; i++) {
        size_t n = kcs_json_quote(NULL, 0, argv[i]);
        char *buf = malloc(n + 1);
        if (!buf || kcs_json_quote(buf, n + 1, argv[i]) != n || strlen(buf) != n) {
            fprintf(stderr, "json-dump: argument %d: kcs_json_quote() length is not what it wrote\n", i);
            return 1;
        }
        int raw_control = 0;
        for (size_t k = 0; k < n; k++)
            raw_control |= (unsigned char)buf[k] < 0x20;
        if (n < 2 || buf[0] != '"' || buf[n - 1] != '"' || raw_control) {
            fprintf(stderr, "json-dump: argument %d: not one JSON string: %s\n", i, buf);
            return 1;
        }
        printf("%s%s", i > 1 ? ", " : "", buf);
        free(buf);
    }
    fputs("]}\n", stdout);

    open_with_strings(&j, KCS_JSON_COMPACT, "compact", argc, argv);
    write_numbers(&j);
    kcs_json_end_object(&j);
    kcs_json_finish(&j);
    return 0;
}
