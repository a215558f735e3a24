/* SPDX-License-Identifier: MIT */
/* kcsteer: the libyaml front end of the design and spec loaders (yaml_doc.h). */
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "base.h"
#include "yaml_doc.h"

int kcs_yaml__has_key(yaml_document_t *doc, const yaml_node_t *map, const char *name)
{
    const size_t len = strlen(name);
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        const yaml_node_t *k = yaml_document_get_node(doc, p->key);
        if (k && k->type == YAML_SCALAR_NODE && k->data.scalar.length == len &&
            memcmp(k->data.scalar.value, name, len) == 0)
            return 1;
    }
    return 0;
}

const char *kcs_yaml__node_kind(const yaml_node_t *n, int empty_is_nothing)
{
    switch (n->type) {
    case YAML_MAPPING_NODE: return "a mapping";
    case YAML_SEQUENCE_NODE: return "a list";
    case YAML_SCALAR_NODE:
        if (empty_is_nothing && n->data.scalar.length == 0 &&
            n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)
            return "nothing";
        return n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE ? "a plain scalar" : "a quoted string";
    default: return "nothing";
    }
}

int kcs_yaml__pair(kcs_yaml_pair *out, yaml_document_t *doc, const yaml_node_pair_t *p,
                   const char *path, int empty_is_nothing, kcs_diag_list *diags)
{
    out->key = yaml_document_get_node(doc, p->key);
    out->val = yaml_document_get_node(doc, p->value);
    out->text = NULL;
    out->has_nul = 0;
    if (!out->key || !out->val)
        return 0;
    if (out->key->type != YAML_SCALAR_NODE)
        return kcs_diag_add(diags, KCS_ESCHEMA, kcs_yaml__loc(path, out->key->start_mark),
                            "expected a key name, got %s",
                            kcs_yaml__node_kind(out->key, empty_is_nothing));
    out->text = kcs_yaml__scalar_text(out->key, &out->has_nul);
    if (!out->text)
        return kcs_diag_add(diags, KCS_ENOMEM, kcs_yaml__loc(path, out->key->start_mark),
                            "out of memory");
    return 1;
}

char *kcs_yaml__scalar_text(const yaml_node_t *n, int *has_nul)
{
    size_t len = n->data.scalar.length;
    *has_nul = memchr(n->data.scalar.value, '\0', len) != NULL;
    char *s = malloc(len + 1);
    if (!s)
        return NULL;
    memcpy(s, n->data.scalar.value, len);
    s[len] = '\0';
    return s;
}

/* The file itself (line 0), or its first character (line 1). */
static kcs_srcloc file_loc(const kcs_yaml_src *src, size_t line)
{
    return (kcs_srcloc){src->path, line, line ? 1 : 0};
}

/* Line and column (1-based) of a byte offset, for reader errors that carry only an offset. */
static kcs_srcloc offset_loc(const kcs_yaml_src *src, size_t off)
{
    kcs_srcloc l = {src->path, 1, 1};
    for (size_t i = 0; i < off && i < src->len; i++) {
        if (src->buf[i] == '\n') {
            l.line++;
            l.column = 1;
        } else if (((unsigned char)src->buf[i] & 0xC0) != 0x80) {
            l.column++;
        }
    }
    return l;
}

static void syntax_error(const kcs_yaml_src *src, yaml_parser_t *p)
{
    kcs_diag_list *diags = src->diags;
    if (p->error == YAML_MEMORY_ERROR) {
        kcs_diag_add(diags, KCS_ENOMEM, file_loc(src, 0), "out of memory");
        return;
    }
    const char *problem = p->problem ? p->problem : "malformed YAML";
    if (p->error == YAML_READER_ERROR) {
        kcs_diag_add(diags, KCS_ESYNTAX, offset_loc(src, p->problem_offset), "%s (byte %zu)",
                     problem, p->problem_offset);
        return;
    }
    if (p->error == YAML_COMPOSER_ERROR && p->context && strstr(p->context, "duplicate anchor")) {
        /* libyaml words this as context "found duplicate anchor; first occurrence" and problem
         * "second occurrence": say it the other way round. */
        kcs_diag_add(diags, KCS_ESYNTAX, kcs_yaml__loc(src->path, p->problem_mark),
                     "duplicate anchor: an anchor name may be defined only once");
        if (diags->count)
            kcs_diag_note(diags, kcs_yaml__loc(src->path, p->context_mark), "first defined here");
        return;
    }
    kcs_diag_add(diags, KCS_ESYNTAX, kcs_yaml__loc(src->path, p->problem_mark), "%s", problem);
    if (p->context && diags->count)
        kcs_diag_note(diags, kcs_yaml__loc(src->path, p->context_mark),
                       "%s", p->context);
}

/* A failed parse: interrupted (the stop flag), or a syntax error. Returns the status. */
static int parse_failed(const kcs_yaml_src *src, yaml_parser_t *parser)
{
    if (kcs_stop_requested()) {
        if (src->report_stop)
            kcs_diag_add(src->diags, KCS_EINTR, file_loc(src, 0), "interrupted");
        return KCS_EINTR;
    }
    syntax_error(src, parser);
    return kcs_diag_status(src->diags);
}

/* libyaml's input: the buffer in 16 kB pieces, refused once the stop flag is set, so
 * that the seconds a hostile file takes to parse end at Ctrl-C (KCS_EINTR). */
typedef struct source {
    const unsigned char *p;
    size_t left;
} source;

static int read_source(void *data, unsigned char *buffer, size_t size, size_t *size_read)
{
    source *s = data;
    if (kcs_stop_requested())
        return 0; /* a reader error; parse_failed() asks the flag again */
    const size_t n = size < s->left ? size : s->left;
    memcpy(buffer, s->p, n);
    s->p += n;
    s->left -= n;
    *size_read = n;
    return 1;
}

static const yaml_char_t *event_anchor(const yaml_event_t *ev)
{
    switch (ev->type) {
    case YAML_SCALAR_EVENT: return ev->data.scalar.anchor;
    case YAML_SEQUENCE_START_EVENT: return ev->data.sequence_start.anchor;
    case YAML_MAPPING_START_EVENT: return ev->data.mapping_start.anchor;
    default: return NULL;
    }
}

/* A first pass over the events refuses nesting deeper than any input needs, and more
 * anchors, before the document is composed: libyaml's time grows with the square of the
 * flow nesting depth and of the number of anchors, so a small file could otherwise keep it
 * busy for minutes. Syntax errors found on the way are reported as usual. */
static int prepass(const kcs_yaml_src *src)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return kcs_diag_add(src->diags, KCS_ENOMEM, file_loc(src, 0), "out of memory");
    source in = {(const unsigned char *)src->buf, src->len};
    yaml_parser_set_input(&parser, read_source, &in);
    int depth = 0, anchors = 0, rc = KCS_OK;
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) {
            rc = parse_failed(src, &parser);
            break;
        }
        yaml_event_type_t type = ev.type;
        if (event_anchor(&ev) && ++anchors > src->max_anchors)
            rc = kcs_diag_add(src->diags, KCS_ESCHEMA, kcs_yaml__loc(src->path, ev.start_mark),
                              "more than %d anchors: not a %s", src->max_anchors, src->what);
        if (type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT) {
            if (++depth > src->max_depth)
                rc = kcs_diag_add(src->diags, KCS_ESCHEMA, kcs_yaml__loc(src->path, ev.start_mark),
                                  "nesting deeper than %d levels: not a %s", src->max_depth,
                                  src->what);
        } else if (type == YAML_SEQUENCE_END_EVENT || type == YAML_MAPPING_END_EVENT) {
            depth--;
        }
        yaml_event_delete(&ev);
        if (rc || type == YAML_STREAM_END_EVENT)
            break;
    }
    yaml_parser_delete(&parser);
    return rc;
}

/* After the first document: a second one (or a syntax error after the first) is an
 * error, and the root must be a mapping. */
static int check_document(const kcs_yaml_src *src, yaml_parser_t *parser, yaml_document_t *doc)
{
    yaml_node_t *root = yaml_document_get_root_node(doc);
    if (!root)
        return kcs_diag_add(src->diags, KCS_ESCHEMA, file_loc(src, 1), "empty %s: expected %s",
                            src->what, src->expect);
    yaml_document_t extra;
    if (!yaml_parser_load(parser, &extra))
        return parse_failed(src, parser);
    int rc = KCS_OK;
    if (yaml_document_get_root_node(&extra))
        rc = kcs_diag_add(src->diags, KCS_ESCHEMA, kcs_yaml__loc(src->path, extra.start_mark),
                          "a %s file holds one YAML document; a second one starts here",
                          src->what);
    else if (root->type != YAML_MAPPING_NODE)
        rc = kcs_diag_add(src->diags, KCS_ESCHEMA, kcs_yaml__loc(src->path, root->start_mark),
                          "expected %s, got %s", src->expect,
                          kcs_yaml__node_kind(root, src->empty_is_nothing));
    yaml_document_delete(&extra);
    return rc;
}

int kcs_yaml__load_mapping(yaml_document_t *doc, const kcs_yaml_src *src)
{
    int rc = prepass(src);
    if (rc)
        return rc;
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return kcs_diag_add(src->diags, KCS_ENOMEM, file_loc(src, 0), "out of memory");
    source in = {(const unsigned char *)src->buf, src->len};
    yaml_parser_set_input(&parser, read_source, &in);
    if (!yaml_parser_load(&parser, doc)) {
        rc = parse_failed(src, &parser);
        yaml_parser_delete(&parser);
        return rc;
    }
    rc = check_document(src, &parser, doc);
    yaml_parser_delete(&parser);
    if (rc)
        yaml_document_delete(doc);
    return rc;
}
