/* io_json_locate.c: where in the text a scene file went wrong: the JSON
 * path being read, its line and column, and the limits checked on the text
 * before jansson builds a tree. */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io_json.h"

/* Scans the JSON text for the value at `want` (a path like
 * "models[2].vertices[5]"), counting lines and columns; the text parsed
 * already, so it is well formed. */
typedef struct scan {
    const char *p, *end;
    size_t line, col;
    const char *want;
    int found;
    size_t found_line, found_col;
} scan;

static void advance(scan *s)
{
    if (*s->p == '\n') {
        s->line++;
        s->col = 1;
    } else {
        s->col++;
    }
    s->p++;
}

static void skip_ws(scan *s)
{
    while (s->p < s->end && (*s->p == ' ' || *s->p == '\t' || *s->p == '\n' || *s->p == '\r'))
        advance(s);
}

static void skip_string(scan *s, char *out, size_t cap)
{
    size_t n = 0;
    advance(s); /* the quote */
    while (s->p < s->end && *s->p != '"') {
        if (*s->p == '\\') {
            advance(s);
            if (s->p >= s->end)
                break;
        }
        if (out != NULL && n + 1 < cap)
            out[n++] = *s->p;
        advance(s);
    }
    if (out != NULL)
        out[n] = '\0';
    if (s->p < s->end)
        advance(s);
}

static void scan_value(scan *s, char *path, size_t len, int depth)
{
    skip_ws(s);
    if (s->found || s->p >= s->end || depth > 200)
        return;
    if (strcmp(path, s->want) == 0) {
        s->found = 1;
        s->found_line = s->line;
        s->found_col = s->col;
        return;
    }
    if (*s->p == '{') {
        advance(s);
        for (;;) {
            char key[128];
            skip_ws(s);
            if (s->p >= s->end || *s->p == '}')
                break;
            skip_string(s, key, sizeof key);
            skip_ws(s);
            if (s->p >= s->end)
                break;
            advance(s); /* the colon */
            snprintf(path + len, 512 - len, "%s%s", len ? "." : "", key);
            scan_value(s, path, strlen(path), depth + 1);
            path[len] = '\0';
            if (s->found)
                return;
            skip_ws(s);
            if (s->p < s->end && *s->p == ',')
                advance(s);
        }
        if (s->p < s->end)
            advance(s);
    } else if (*s->p == '[') {
        size_t i = 0;
        advance(s);
        for (;; i++) {
            skip_ws(s);
            if (s->p >= s->end || *s->p == ']')
                break;
            const char *before = s->p;
            snprintf(path + len, 512 - len, "[%zu]", i);
            scan_value(s, path, strlen(path), depth + 1);
            path[len] = '\0';
            if (s->found)
                return;
            if (s->p == before) /* too deep to descend: step over it */
                advance(s);
            skip_ws(s);
            if (s->p < s->end && *s->p == ',')
                advance(s);
        }
        if (s->p < s->end)
            advance(s);
    } else if (*s->p == '"') {
        skip_string(s, NULL, 0);
    } else { /* a scalar: at least one character, so every loop advances
              * (strchr finds the terminating NUL: a NUL byte in the text
              * counted as a delimiter and the scan stood still) */
        do
            advance(s);
        while (s->p < s->end && *s->p != '\0' && !strchr(",]} \t\r\n", *s->p));
    }
}

scm_status scm__json_fail(loader *ld, scm_status status, const char *fmt, ...)
{
    char what[384], path[512];
    scan s;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    memset(&s, 0, sizeof s);
    s.p = ld->text;
    s.end = ld->text + ld->len;
    s.line = s.col = 1;
    s.want = ld->path;
    path[0] = '\0';
    scan_value(&s, path, 0, 0);
    if (s.found)
        return scm__fail(ld->err, status, "%s:%zu:%zu: %s: %s", ld->name, s.found_line,
                         s.found_col, ld->path_len ? ld->path : "(document)", what);
    return scm__fail(ld->err, status, "%s: %s: %s", ld->name,
                     ld->path_len ? ld->path : "(document)", what);
}

size_t scm__json_enter_key(loader *ld, const char *key)
{
    size_t old = ld->path_len;
    ld->path_len += (size_t)snprintf(ld->path + old, sizeof ld->path - old, "%s%s",
                                     old ? "." : "", key);
    if (ld->path_len >= sizeof ld->path)
        ld->path_len = sizeof ld->path - 1;
    return old;
}

size_t scm__json_enter_index(loader *ld, size_t i)
{
    size_t old = ld->path_len;
    ld->path_len += (size_t)snprintf(ld->path + old, sizeof ld->path - old, "[%zu]", i);
    if (ld->path_len >= sizeof ld->path)
        ld->path_len = sizeof ld->path - 1;
    return old;
}

void scm__json_leave(loader *ld, size_t old)
{
    ld->path_len = old;
    ld->path[old] = '\0';
}

scm_status scm__json_passed_on(loader *ld, scm_status st)
{
    char inner[SCM_ERROR_MESSAGE_SIZE];
    snprintf(inner, sizeof inner, "%s", ld->err ? ld->err->message : "");
    return scm__json_fail(ld, st, "%s", inner);
}

/* "models[0].vertices[0][0]"; "(document)" at the top. */
void scm__json_path_at(const char *text, size_t len, size_t offset, char *out, size_t cap)
{
    struct {
        int object, has_key;
        size_t index;
        char key[64];
    } level[64];
    size_t depth = 0, i = 0, n = 0, k;
    int want_key = 0;
    if (offset > len)
        offset = len;
    while (i < offset) {
        char ch = text[i];
        if (ch == '"') { /* a string: a key when one is wanted */
            size_t j = i + 1, m = 0;
            int key = depth > 0 && level[depth - 1].object && want_key;
            while (j < len && text[j] != '"') {
                if (text[j] == '\\')
                    j++;
                if (key && m + 1 < sizeof level[0].key && j < len)
                    level[depth - 1].key[m++] = text[j];
                j++;
            }
            if (key) {
                level[depth - 1].key[m] = '\0';
                level[depth - 1].has_key = 1;
                want_key = 0;
            }
            i = j + 1;
            continue;
        }
        if ((ch == '{' || ch == '[') && depth < 64) {
            level[depth].object = ch == '{';
            level[depth].has_key = 0;
            level[depth].index = 0;
            want_key = ch == '{';
            depth++;
        } else if ((ch == '}' || ch == ']') && depth > 0) {
            depth--;
        } else if (ch == ',' && depth > 0) {
            if (level[depth - 1].object) {
                level[depth - 1].has_key = 0;
                want_key = 1;
            } else {
                level[depth - 1].index++;
            }
        }
        i++;
    }
    out[0] = '\0';
    for (k = 0; k < depth && n < cap; k++) {
        if (level[k].object && level[k].has_key)
            n += (size_t)snprintf(out + n, cap - n, "%s%s", n ? "." : "", level[k].key);
        else if (!level[k].object)
            n += (size_t)snprintf(out + n, cap - n, "[%zu]", level[k].index);
    }
    if (out[0] == '\0')
        snprintf(out, cap, "(document)");
}

/* ---- the size of the tree, before it is built ------------------------- */

/* What jansson's tree costs, roughly, per value (the struct, its malloc
 * header, an array's or object's table), and the bound the loader keeps
 * the tree under: TREE_FACTOR times the text plus TREE_SLACK. A text of
 * "[],[],..." would otherwise take some 50 times its size. */
#define SCALAR_COST 48
#define CONTAINER_COST 160
#define MEMBER_COST 16
#define TREE_FACTOR 32
#define TREE_SLACK ((size_t)1 << 20)

/* Walks the text once without building anything: the deepest nesting, the
 * longest array or object and the tree's estimated bytes, each refused
 * past its limit with the line and column where it was passed. The syntax
 * is jansson's to check: anything unexpected is stepped over. */
scm_status scm__json_measure_text(const loader *ld, scm_error *err)
{
    size_t count[64], depth = 0, line = 1, col = 1, cost = 0;
    size_t budget = ld->len <= (SIZE_MAX - TREE_SLACK) / TREE_FACTOR
                        ? ld->len * TREE_FACTOR + TREE_SLACK
                        : SIZE_MAX;
    size_t max_depth = ld->def.max_depth < 63 ? ld->def.max_depth : 63;
    const char *p = ld->text, *end = ld->text + ld->len;
    int value_start = 1;
    while (p < end) {
        char ch = *p;
        size_t item_cost = 0;
        if (ch == '"') { /* a string: to its closing quote */
            const char *q = p + 1;
            while (q < end && *q != '"')
                q += (*q == '\\' && q + 1 < end) ? 2 : 1;
            item_cost = SCALAR_COST + (size_t)(q - p);
            for (; p < end && p <= q; p++)
                col++;
        } else if (ch == '[' || ch == '{') {
            item_cost = CONTAINER_COST;
            if (depth >= max_depth)
                return scm__fail(err, SCM_ERR_LIMIT, "%s:%zu:%zu: nested deeper than the "
                                 "limit %zu", ld->name, line, col, ld->def.max_depth);
        } else if (ch == ']' || ch == '}') {
            if (depth > 0)
                depth--;
        } else if (ch == '\n') {
            line++;
            col = 0;
        } else if (strchr(",: \t\r", ch) == NULL) { /* a number or a literal */
            while (p + 1 < end && strchr(",:]} \t\r\n\"[{", p[1]) == NULL) {
                p++;
                col++;
            }
            item_cost = SCALAR_COST;
        }
        if (item_cost > 0) {
            if (value_start && depth > 0 && ++count[depth - 1] > ld->def.max_items)
                return scm__fail(err, SCM_ERR_LIMIT, "%s:%zu:%zu: more than %zu entries in "
                                 "one array or object (the limit)", ld->name, line, col,
                                 ld->def.max_items);
            cost += item_cost + MEMBER_COST;
            if (cost > budget)
                return scm__fail(err, SCM_ERR_LIMIT, "%s:%zu:%zu: the document's tree would "
                                 "take more than %zu bytes (%d times its size): too many "
                                 "small values", ld->name, line, col, budget, TREE_FACTOR);
            value_start = 0;
            if (ch == '[' || ch == '{')
                count[depth++] = 0;
        }
        if (ch == ',' || ch == '[' || ch == '{') /* an entry begins next; after a
                                                    key's ':' it does not */
            value_start = 1;
        if (ch != '"') {
            p++;
            col++;
        }
    }
    return SCM_OK;
}
