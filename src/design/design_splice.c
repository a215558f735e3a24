/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: splice new values into the user's design text (include/kcsteer/design_splice.h).
 *
 * libyaml's events carry each scalar's start and end marks; the text between them is
 * replaced and everything else is copied, so comments, key order, flow style and layout
 * survive. Marks count characters, not bytes, so they are turned into byte offsets
 * through (line, column) on the UTF-8 text.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include <kcsteer/design_splice.h>
#include <kcsteer/units.h>

#include "../base/base.h"
#include "design_priv.h"

#define MAX_DEPTH 32
#define PATH_MAX_LEN 256

typedef struct frame {
    int is_map;
    int flow;
    int want_key;
    char path[PATH_MAX_LEN];   ///< "front.tyre"; "" at the root
    char key[96];              ///< the current key (maps)
    size_t index;              ///< the current item (lists)
    size_t key_col;            ///< column of the keys of this mapping (block style)
    size_t last_end;           ///< byte offset of the end of the last value
    size_t end;                ///< byte offset of the mapping's end event
    int replaced;              ///< inside a node that a value replaces: no edits
    size_t replace_edit;       ///< 1 + the edit that replaces this node (0: none)
} frame;

/* A mapping seen, for adding a missing key to it. */
typedef struct mapinfo {
    char path[PATH_MAX_LEN];
    int flow;
    size_t key_col, last_end, end;
} mapinfo;

typedef struct edit {
    size_t at, cut;   ///< replace text[at, at + cut)
    char text[512];
} edit;

typedef struct splicer {
    const char *text;
    size_t len;
    size_t *line_start; ///< byte offset of each line
    size_t n_lines;
    mapinfo maps[256];
    size_t n_maps;
    size_t cap_ed;           ///< room in the edit list
    const char *design_file; ///< where the text was read (its relative paths' folder)
    const char *target;      ///< where it is written; NULL: paths kept as written
} splicer;

static size_t byte_at(const splicer *s, yaml_mark_t m)
{
    if (m.line >= s->n_lines)
        return s->len;
    size_t b = s->line_start[m.line];
    for (size_t c = 0; c < m.column && b < s->len && s->text[b] != '\n'; c++) {
        b++;
        while (b < s->len && ((unsigned char)s->text[b] & 0xC0) == 0x80)
            b++;
    }
    return b;
}

/* The unit part of a quantity's text, with the spaces before it (" mm" of "460 mm"). */
static const char *unit_tail(const char *t)
{
    while (*t == ' ')
        t++; /* spaces only: a tab stops the scan (the written text has none) */
    return *t == '\t' ? t : kcs_units__skip_number(t);
}

/* x with @p digits significant digits, in positional notation, trailing zeros dropped. */
static void format_number(char *buf, size_t size, double x, int digits)
{
    if (x == 0.0) {
        snprintf(buf, size, "0");
        return;
    }
    int mag = (int)floor(log10(fabs(x)));
    int dec = digits - 1 - mag;
    if (dec < 0 && mag < 15) {
        /* 1338.75 to 3 digits: 1340, not 1.34e+03. */
        const double p = pow(10.0, -dec);
        snprintf(buf, size, "%.0f", round(x / p) * p);
        return;
    }
    if (dec < 0 || dec > 20) {
        snprintf(buf, size, "%.*g", digits, x);
        return;
    }
    snprintf(buf, size, "%.*f", dec, x);
    if (strchr(buf, '.')) {
        size_t n = strlen(buf);
        while (n > 0 && buf[n - 1] == '0')
            buf[--n] = '\0';
        if (n > 0 && buf[n - 1] == '.')
            buf[--n] = '\0';
    }
}

/* The new text of a value written as @p old ("460 mm"): the same unit and spacing. */
static int value_text(char *buf, size_t size, const kcs_splice_value *v, const char *old)
{
    const char *tail = unit_tail(old);
    const char *u = tail;
    while (*u == ' ')
        u++;
    double scale = v->field->default_scale;
    if (*u) {
        kcs_unit unit;
        if (kcs_unit_parse(&unit, u, strlen(u), NULL, NULL) != KCS_OK)
            return KCS_EINVAL;
        scale = unit.scale;
    }
    char num[64];
    format_number(num, sizeof num, v->si / scale, v->digits);
    int w = snprintf(buf, size, "%s%s", num, tail);
    /* snprintf's result is checked: a unit too long for the buffer is refused. */
    return w > 0 && (size_t)w < size ? KCS_OK : KCS_EINVAL;
}

static void join(char *out, size_t size, const char *a, const char *b)
{
    if (snprintf(out, size, "%s%s%s", a, a[0] ? "." : "", b) >= (int)size)
        out[0] = '#'; /* too long to be a field path */
}

/* A comment after the value stays in its column: the spaces before it absorb the change
 * of the value's length (at least one is kept). */
static void keep_comment_column(const splicer *s, edit *x)
{
    size_t sp = 0, end = x->at + x->cut;
    while (end + sp < s->len && s->text[end + sp] == ' ')
        sp++;
    if (!sp || end + sp >= s->len || s->text[end + sp] != '#')
        return;
    const long grow = (long)strlen(x->text) - (long)x->cut;
    const long want = (long)sp - grow < 1 ? 1 : (long)sp - grow;
    size_t tl = strlen(x->text);
    if (tl + (size_t)want >= sizeof x->text)
        return;
    memset(x->text + tl, ' ', (size_t)want);
    x->text[tl + (size_t)want] = '\0';
    x->cut += sp;
}

/* The path of list @p f's current item: "steering.valve_curves[1]"; "#" below a path
 * that is not one. */
static void item_path(char *out, size_t size, const frame *f)
{
    if (f->path[0] == '#' || snprintf(out, size, "%s[%zu]", f->path, f->index) >= (int)size)
        snprintf(out, size, "#");
}

/* The edit of the scalar at [b0, b1) when it is the value at @p path of an entry of @p v. */
static void replace_scalar(const splicer *s, const kcs_splice_value *v, size_t n, int *found, edit *ed,
                           size_t *n_ed, const char *path, const yaml_event_t *e, size_t b0, size_t b1,
                           int *rc, kcs_error *err)
{
    for (size_t i = 0; i < n && path[0] != '#'; i++) {
        if (found[i] || strcmp(path, v[i].field->path) != 0)
            continue;
        found[i] = 1;
        edit *x = &ed[(*n_ed)++];
        x->at = b0;
        x->cut = b1 - b0;
        if (value_text(x->text, sizeof x->text, &v[i], (const char *)e->data.scalar.value))
            *rc = kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: cannot read the unit of '%s'",
                                path, (const char *)e->data.scalar.value);
        else
            keep_comment_column(s, x);
    }
}

/* The text of @p path as a YAML scalar: plain where that reads back the same, else quoted. */
static int path_scalar(char *buf, size_t size, const char *path)
{
    int plain = path[0] != '\0' && strchr("-?:,[]{}#&*!|>'\"%@`~", path[0]) == NULL;
    for (const char *c = path; *c && plain; c++)
        plain = (unsigned char)*c > 0x20 && (unsigned char)*c < 0x7f && !strchr("#:,\"\\{}[]", *c);
    if (plain)
        return snprintf(buf, size, "%s", path) < (int)size ? KCS_OK : KCS_EINVAL;
    size_t k = 0;
    buf[k++] = '"';
    for (const char *c = path; *c; c++) {
        if (k + 4 > size)
            return KCS_EINVAL;
        if (*c == '"' || *c == '\\')
            buf[k++] = '\\';
        buf[k++] = *c;
    }
    buf[k++] = '"';
    buf[k] = '\0';
    return KCS_OK;
}

/* The design's file names (a tyre property file, a K&C data source's from:), relative to
 * the folder the text is read from: rewritten for the folder it is written to. */
static void rebase_path(const splicer *s, edit *ed, size_t *n_ed, const char *path,
                        const char *key, const yaml_event_t *e, size_t b0, size_t b1, int *rc,
                        kcs_error *err)
{
    const char *given = (const char *)e->data.scalar.value;
    size_t pl = strlen(path);
    int is_file = (pl > 14 && strcmp(path + pl - 14, ".property_file") == 0) ||
                  strcmp(key, "from") == 0;
    if (!s->target || !is_file || given[0] == '/' || given[0] == '\0')
        return;
    char *text = kcs_design__rebased_path(given, s->design_file, s->target);
    if (!text) {
        *rc = kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
        return;
    }
    if (strcmp(text, given) != 0) {
        if (*n_ed == s->cap_ed)
            *rc = kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: too many file names", path);
        else {
            edit *x = &ed[(*n_ed)++];
            x->at = b0;
            x->cut = b1 - b0;
            if (path_scalar(x->text, sizeof x->text, text))
                *rc = kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: file name too long", path);
            else
                keep_comment_column(s, x);
        }
    }
    free(text);
}

/* The edit that writes v[i] in place of the mapping or list given for its field (a K&C
 * data source {from: ...}): the value in the field's default unit. */
static void replace_node(const splicer *s, const kcs_splice_value *v, edit *ed, size_t *n_ed,
                         frame *f, size_t b0, int *rc, kcs_error *err)
{
    const char *u = v->field->default_unit;
    char def[64];
    snprintf(def, sizeof def, "0%s%s", u[0] ? " " : "", u);
    if (*n_ed == s->cap_ed) {
        *rc = kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: too many edits", v->field->path);
        return;
    }
    edit *x = &ed[(*n_ed)++];
    x->at = b0;
    x->cut = 0;
    if (value_text(x->text, sizeof x->text, v, def))
        *rc = kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: no unit to write it in",
                            v->field->path);
    f->replaced = 1;
    f->replace_edit = *n_ed;
}

/* Walk the events: replace the scalars of @p v, note the mappings. found[i] = 1 when the
 * value of v[i] is written in the file. */
static int walk(splicer *s, const kcs_splice_value *v, size_t n, int *found, edit *ed,
                size_t *n_ed, kcs_error *err)
{
    yaml_parser_t p;
    if (!yaml_parser_initialize(&p))
        return kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    yaml_parser_set_input_string(&p, (const unsigned char *)s->text, s->len);
    frame st[MAX_DEPTH];
    int depth = 0, rc = KCS_OK, done = 0;
    while (!done && rc == KCS_OK) {
        yaml_event_t e;
        if (!yaml_parser_parse(&p, &e)) {
            rc = kcs_error_set(err, KCS_ESYNTAX, (kcs_srcloc){0}, "the design is not valid YAML");
            break;
        }
        frame *top = depth ? &st[depth - 1] : NULL;
        const size_t b0 = byte_at(s, e.start_mark), b1 = byte_at(s, e.end_mark);
        switch (e.type) {
        case YAML_MAPPING_START_EVENT:
        case YAML_SEQUENCE_START_EVENT:
            if (depth == MAX_DEPTH) {
                rc = kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "the design nests too deeply");
                break;
            }
            st[depth] = (frame){0};
            st[depth].is_map = e.type == YAML_MAPPING_START_EVENT;
            st[depth].flow = st[depth].is_map ? e.data.mapping_start.style == YAML_FLOW_MAPPING_STYLE
                                              : e.data.sequence_start.style == YAML_FLOW_SEQUENCE_STYLE;
            st[depth].want_key = 1;
            /* A list item's path has its index: steering.valve_curves[1].pressure[3]. */
            if (top && top->is_map && top->path[0] != '#')
                join(st[depth].path, sizeof st[depth].path, top->path, top->key);
            else if (top)
                item_path(st[depth].path, sizeof st[depth].path, top);
            st[depth].replaced = top && top->replaced;
            for (size_t i = 0; i < n && top && top->is_map && !top->replaced; i++)
                if (!found[i] && strcmp(st[depth].path, v[i].field->path) == 0) {
                    found[i] = 1;
                    replace_node(s, &v[i], ed, n_ed, &st[depth], b0, &rc, err);
                    break;
                }
            depth++;
            break;
        case YAML_MAPPING_END_EVENT:
        case YAML_SEQUENCE_END_EVENT: {
            frame *f = &st[--depth];
            f->end = b0;
            if (f->replace_edit) {
                /* A block node's end mark is the next key's: cut at its last value. */
                edit *x = &ed[f->replace_edit - 1];
                size_t stop = f->flow ? b1 : f->last_end;
                while (stop > x->at && (s->text[stop - 1] == ' ' || s->text[stop - 1] == '\n'))
                    stop--;
                x->cut = stop > x->at ? stop - x->at : 0;
            }
            if (f->is_map && f->path[0] != '#' && s->n_maps < sizeof s->maps / sizeof s->maps[0]) {
                mapinfo *m = &s->maps[s->n_maps++];
                snprintf(m->path, sizeof m->path, "%s", f->path);
                m->flow = f->flow;
                m->key_col = f->key_col;
                m->last_end = f->last_end;
                m->end = f->end;
            }
            if (depth) {
                st[depth - 1].last_end = b1;
                st[depth - 1].want_key = 1;
                st[depth - 1].index += !st[depth - 1].is_map;
            }
            break;
        }
        case YAML_SCALAR_EVENT:
            if (!top)
                break;
            if (!top->is_map) {
                top->last_end = b1;
                char ip[PATH_MAX_LEN];
                item_path(ip, sizeof ip, top);
                top->index++;
                if (!top->replaced)
                    replace_scalar(s, v, n, found, ed, n_ed, ip, &e, b0, b1, &rc, err);
                break;
            }
            if (top->want_key) {
                snprintf(top->key, sizeof top->key, "%.*s", (int)e.data.scalar.length,
                         (const char *)e.data.scalar.value);
                if (!top->key_col)
                    top->key_col = e.start_mark.column + 1; /* 1-based: 0 = unset */
                top->want_key = 0;
                break;
            }
            top->want_key = 1;
            top->last_end = b1;
            if (top->path[0] == '#' || top->replaced)
                break;
            char path[PATH_MAX_LEN];
            join(path, sizeof path, top->path, top->key);
            size_t before = *n_ed;
            replace_scalar(s, v, n, found, ed, n_ed, path, &e, b0, b1, &rc, err);
            if (*n_ed == before)
                rebase_path(s, ed, n_ed, path, top->key, &e, b0, b1, &rc, err);
            break;
        case YAML_STREAM_END_EVENT:
            done = 1;
            break;
        default:
            break;
        }
        yaml_event_delete(&e);
    }
    yaml_parser_delete(&p);
    return rc;
}

/* The edit that adds v (not written) to its parent mapping. */
static int add_missing(const splicer *s, const kcs_splice_value *v, edit *x, kcs_error *err)
{
    const char *path = v->field->path, *dot = strrchr(path, '.');
    char parent[PATH_MAX_LEN];
    snprintf(parent, sizeof parent, "%.*s", dot ? (int)(dot - path) : 0, path);
    const char *key = dot ? dot + 1 : path;
    char val[160];
    const char *u = v->field->default_unit;
    char def[64];
    snprintf(def, sizeof def, "0%s%s", u[0] ? " " : "", u); /* as if written "0 N*m/deg" */
    if (value_text(val, sizeof val, v, def))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: no unit to write it in", path);
    const mapinfo *m = NULL;
    for (size_t i = 0; i < s->n_maps && !m; i++)
        if (strcmp(s->maps[i].path, parent) == 0)
            m = &s->maps[i];
    static const char note[] = "# added by kcsteer optimise: free, not written in the base design";
    if (m && m->flow) {
        x->at = m->end;
        x->cut = 0;
        return snprintf(x->text, sizeof x->text, ", %s: %s", key, val) < (int)sizeof x->text
                   ? KCS_OK : kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: too long", path);
    }
    if (m) {
        /* After the line that holds the mapping's last value, at its keys' indentation. */
        size_t at = m->last_end;
        while (at < s->len && s->text[at] != '\n')
            at++;
        x->at = at < s->len ? at + 1 : s->len;
        x->cut = 0;
        int col = m->key_col ? (int)m->key_col - 1 : 0;
        int w = snprintf(x->text, sizeof x->text, "%s%*s%s: %s  %s\n", at < s->len ? "" : "\n", col,
                         "", key, val, note);
        return w < (int)sizeof x->text
                   ? KCS_OK : kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: too long", path);
    }
    if (!dot || strchr(parent, '.'))
        return kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0},
                             "%s: its parent '%s' is not in the design file", path, parent);
    x->at = s->len;
    x->cut = 0;
    int w = snprintf(x->text, sizeof x->text, "%s%s:\n  %s: %s  %s\n",
                     s->len && s->text[s->len - 1] != '\n' ? "\n" : "", parent, key, val, note);
    return w < (int)sizeof x->text
               ? KCS_OK : kcs_error_set(err, KCS_EINVAL, (kcs_srcloc){0}, "%s: too long", path);
}

static int by_offset(const void *a, const void *b)
{
    const edit *x = a, *y = b;
    return x->at < y->at ? -1 : x->at > y->at;
}

int kcs_design_splice(char **out, size_t *out_len, const char *text, size_t len,
                      const kcs_splice_value *v, size_t n, const char *design_file,
                      const char *target, const char *header, size_t *added, kcs_error *err)
{
    *out = NULL;
    *out_len = 0;
    if (added)
        *added = 0;
    static splicer zero;
    splicer s = zero;
    s.text = text;
    s.len = len;
    s.design_file = design_file;
    s.target = target;
    s.cap_ed = n + len / 8 + 1; /* a value each, and a file name per key at the most */
    s.line_start = malloc((len + 2) * sizeof *s.line_start);
    edit *ed = calloc(s.cap_ed, sizeof *ed);
    int *found = calloc(n ? n : 1, sizeof *found);
    int rc = KCS_OK;
    if (!s.line_start || !ed || !found) {
        rc = kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
        goto done;
    }
    s.line_start[s.n_lines++] = 0;
    for (size_t i = 0; i < len; i++)
        if (text[i] == '\n')
            s.line_start[s.n_lines++] = i + 1;
    size_t n_ed = 0;
    rc = walk(&s, v, n, found, ed, &n_ed, err);
    for (size_t i = 0; i < n && rc == KCS_OK; i++)
        if (!found[i]) {
            rc = add_missing(&s, &v[i], &ed[n_ed++], err);
            if (added)
                ++*added;
        }
    if (rc)
        goto done;
    qsort(ed, n_ed, sizeof *ed, by_offset);
    size_t hl = header ? strlen(header) : 0, cap = len + hl * 2 + 64 + n_ed * sizeof ed->text;
    char *o = malloc(cap + 1);
    if (!o) {
        rc = kcs_error_set(err, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
        goto done;
    }
    size_t k = 0;
    for (const char *h = header; h && *h;) {
        const char *nl = strchr(h, '\n');
        size_t l = nl ? (size_t)(nl - h) : strlen(h);
        k += (size_t)sprintf(o + k, "#%s%.*s\n", l ? " " : "", (int)l, h);
        h += l + (nl != NULL);
    }
    size_t at = 0;
    for (size_t i = 0; i < n_ed; i++) {
        memcpy(o + k, text + at, ed[i].at - at);
        k += ed[i].at - at;
        size_t tl = strlen(ed[i].text);
        memcpy(o + k, ed[i].text, tl);
        k += tl;
        at = ed[i].at + ed[i].cut;
    }
    memcpy(o + k, text + at, len - at);
    k += len - at;
    o[k] = '\0';
    *out = o;
    *out_len = k;
done:
    free(s.line_start);
    free(ed);
    free(found);
    return rc;
}
