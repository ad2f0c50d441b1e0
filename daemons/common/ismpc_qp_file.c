/* Plain-text QP files (see ismpc_qp_file.h for the format). */
#include "ismpc_qp_file.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_errmsg.h"
#include "ismpc_status.h"

/* Largest dimension accepted from a file: keeps the storage size far from overflow. */
#define QP_FILE_MAX_DIM 1000000L

/* ---------------------------------------------------------------------------------------------
 * Writing
 * ------------------------------------------------------------------------------------------- */

static void write_block(FILE *fp, const char *name, const double *v, long rows, long cols)
{
    long i, j;
    fprintf(fp, "%s", name);
    if (rows * cols == 0) {
        fputc('\n', fp);
        return;
    }
    for (i = 0; i < rows; ++i) {
        fputc('\n', fp);
        for (j = 0; j < cols; ++j) {
            fprintf(fp, j == 0 ? "%.17g" : " %.17g", v[i * cols + j]);
        }
    }
    fputc('\n', fp);
}

int ismpc_qp_file_write(const char *path, const ismpc_qp_problem_t *p, char *err, size_t errlen)
{
    FILE *fp;
    long n, meq, min;
    int failed;

    if (path == NULL || p == NULL) {
        ismpc_errmsg(err, errlen, "ismpc_qp_file_write: NULL argument");
        return ISMPC_ERR_ARG;
    }
    n = p->dims.n;
    meq = p->dims.meq;
    min = p->dims.min;
    if (n < 1 || meq < 0 || min < 0 || p->H == NULL || p->f == NULL
        || (meq > 0 && (p->Aeq == NULL || p->beq == NULL))
        || (min > 0 && (p->A == NULL || p->lb == NULL || p->ub == NULL))) {
        ismpc_errmsg(err, errlen, "%s: invalid problem (dims %ld %ld %ld or a NULL array)", path, n,
                meq, min);
        return ISMPC_ERR_ARG;
    }
    fp = fopen(path, "w");
    if (fp == NULL) {
        ismpc_errmsg(err, errlen, "%s: cannot open for writing: %s", path, strerror(errno));
        return ISMPC_ERR_UNSUPPORTED;
    }
    fprintf(fp, "ismpc-qp 1\ndims %ld %ld %ld\n", n, meq, min);
    write_block(fp, "H", p->H, n, n);
    write_block(fp, "f", p->f, 1, n);
    write_block(fp, "Aeq", p->Aeq, meq, n);
    write_block(fp, "beq", p->beq, meq > 0 ? 1 : 0, meq);
    write_block(fp, "A", p->A, min, n);
    write_block(fp, "lb", p->lb, min > 0 ? 1 : 0, min);
    write_block(fp, "ub", p->ub, min > 0 ? 1 : 0, min);
    failed = ferror(fp);
    if (fclose(fp) != 0 || failed) {
        ismpc_errmsg(err, errlen, "%s: write failed: %s", path, strerror(errno));
        return ISMPC_ERR_UNSUPPORTED;
    }
    return ISMPC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Reading
 * ------------------------------------------------------------------------------------------- */

typedef struct {
    const char *path;
    char *text;    /* whole file, NUL terminated */
    char *pos;     /* next unread character */
    int line;      /* line of pos */
    char *tok;     /* current token (NUL terminated in place), NULL at end of file */
    int tok_line;  /* line the current token starts on */
    char *err;
    size_t errlen;
    long n, meq, min;     /* dims, once read */
    const char *section;  /* last section whose numbers were read ("dims" after the dims line) */
    long count;           /* how many numbers that section holds */
} reader_t;

/* How a section's count follows from dims, for the messages. */
static const char *section_size(const char *name)
{
    static const char *const table[][2] = {{"dims", "n meq min"}, {"H", "n*n"}, {"f", "n"},
                                           {"Aeq", "meq*n"},     {"beq", "meq"}, {"A", "min*n"},
                                           {"lb", "min"},        {"ub", "min"}};
    size_t i;
    for (i = 0; i < sizeof(table) / sizeof(table[0]); ++i) {
        if (strcmp(table[i][0], name) == 0) {
            return table[i][1];
        }
    }
    return NULL;
}

static int is_number(const char *t)
{
    char *end;
    (void)strtod(t, &end);
    return end != t && *end == '\0';
}

/* Advance to the next token; returns 0 at end of file. */
static int next_token(reader_t *r)
{
    char *p = r->pos;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == '\f' || *p == '\v') {
            if (*p == '\n') {
                r->line++;
            }
            p++;
        }
        if (*p == '#') {
            while (*p != '\0' && *p != '\n') {
                p++;
            }
            continue;
        }
        break;
    }
    if (*p == '\0') {
        /* at the end, point at the line of the last token: that is where data is missing */
        r->pos = p;
        r->tok = NULL;
        if (r->tok_line == 0) {
            r->tok_line = r->line;
        }
        return 0;
    }
    r->tok = p;
    r->tok_line = r->line;
    while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n' && *p != '\f'
           && *p != '\v') {
        p++;
    }
    if (*p != '\0') {
        if (*p == '\n') {
            r->line++;
        }
        *p = '\0';
        p++;
    }
    r->pos = p;
    return 1;
}

/* Print at most 32 characters of a token. */
static const char *short_tok(const char *t, char *buf, size_t size)
{
    size_t len = strlen(t);
    if (len < size) {
        return t;
    }
    memcpy(buf, t, size - 4);
    strcpy(buf + size - 4, "...");
    return buf;
}

static int parse_error(const reader_t *r, const char *section, const char *what)
{
    ismpc_errmsg(r->err, r->errlen, "%s:%d: section %s: %s", r->path, r->tok_line, section, what);
    return ISMPC_ERR_PARSE;
}

/* The current token is a number beyond the last section's count; @p key should have followed. */
static int too_many_numbers(const reader_t *r, const char *key)
{
    char msg[240], b[36], where[48] = "after the last section";
    if (key != NULL) {
        snprintf(where, sizeof(where), "where section '%s' should start", key);
    }
    if (strcmp(r->section, "dims") == 0) {
        snprintf(msg, sizeof(msg), "three counts (n meq min) expected, found a fourth number '%s' "
                 "%s", short_tok(r->tok, b, sizeof(b)), where);
        return parse_error(r, "dims", msg);
    }
    snprintf(msg, sizeof(msg), "more numbers than the %ld that dims %ld %ld %ld gives it (%s): "
             "found '%s' %s", r->count, r->n, r->meq, r->min, section_size(r->section),
             short_tok(r->tok, b, sizeof(b)), where);
    return parse_error(r, r->section, msg);
}

/* Expect the keyword @p key as the next token. A number in its place means the section before
 * holds more numbers than dims gives it. */
static int expect_keyword(reader_t *r, const char *key)
{
    char msg[240], b[36];
    if (!next_token(r)) {
        snprintf(msg, sizeof(msg), "unexpected end of file, expected section '%s'", key);
        return parse_error(r, key, msg);
    }
    if (strcmp(r->tok, key) != 0) {
        if (r->section != NULL && is_number(r->tok)) {
            return too_many_numbers(r, key);
        }
        snprintf(msg, sizeof(msg), "expected section '%s', found '%s'", key,
                 short_tok(r->tok, b, sizeof(b)));
        return parse_error(r, key, msg);
    }
    return ISMPC_OK;
}

static int parse_count(reader_t *r, const char *what, long *out)
{
    char msg[160], b[36], *end;
    long v;
    if (!next_token(r)) {
        snprintf(msg, sizeof(msg), "unexpected end of file, expected %s", what);
        return parse_error(r, "dims", msg);
    }
    errno = 0;
    v = strtol(r->tok, &end, 10);
    if (end == r->tok || *end != '\0' || errno == ERANGE) {
        snprintf(msg, sizeof(msg), "expected an integer %s, found '%s'", what,
                 short_tok(r->tok, b, sizeof(b)));
        return parse_error(r, "dims", msg);
    }
    if (v < 0) {
        snprintf(msg, sizeof(msg), "negative %s (%ld)", what, v);
        return parse_error(r, "dims", msg);
    }
    if (v > QP_FILE_MAX_DIM) {
        snprintf(msg, sizeof(msg), "%s %ld is larger than the supported %ld", what, v,
                 QP_FILE_MAX_DIM);
        return parse_error(r, "dims", msg);
    }
    *out = v;
    return ISMPC_OK;
}

/* Section keyword followed by exactly @p count numbers. */
static int parse_section(reader_t *r, const char *name, double *dst, long count)
{
    char msg[240], b[36], *end;
    long i;
    int rc = expect_keyword(r, name);
    if (rc != ISMPC_OK) {
        return rc;
    }
    for (i = 0; i < count; ++i) {
        if (!next_token(r)) {
            snprintf(msg, sizeof(msg), "missing numbers: expected %ld (%s for dims %ld %ld %ld), "
                     "found %ld before the end of the file", count, section_size(name), r->n,
                     r->meq, r->min, i);
            return parse_error(r, name, msg);
        }
        dst[i] = strtod(r->tok, &end);
        if (end == r->tok || *end != '\0') {
            if (section_size(r->tok) != NULL) {
                snprintf(msg, sizeof(msg), "%ld numbers where dims %ld %ld %ld needs %ld (%s), "
                         "then section '%s'", i, r->n, r->meq, r->min, count, section_size(name),
                         r->tok);
            } else {
                snprintf(msg, sizeof(msg), "expected a number (%ld of %ld), found '%s'", i + 1,
                         count, short_tok(r->tok, b, sizeof(b)));
            }
            return parse_error(r, name, msg);
        }
    }
    r->section = name;
    r->count = count;
    return ISMPC_OK;
}

static int load_text(const char *path, char **text, char *err, size_t errlen)
{
    FILE *fp = fopen(path, "rb");
    size_t cap = 4096, len = 0, got;
    char *buf;
    if (fp == NULL) {
        ismpc_errmsg(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return ISMPC_ERR_UNSUPPORTED;
    }
    buf = malloc(cap);
    if (buf == NULL) {
        fclose(fp);
        ismpc_errmsg(err, errlen, "%s: out of memory", path);
        return ISMPC_ERR_MEMORY;
    }
    while ((got = fread(buf + len, 1, cap - len - 1, fp)) > 0) {
        len += got;
        if (cap - len - 1 == 0) {
            char *bigger = realloc(buf, cap * 2);
            if (bigger == NULL) {
                free(buf);
                fclose(fp);
                ismpc_errmsg(err, errlen, "%s: out of memory", path);
                return ISMPC_ERR_MEMORY;
            }
            buf = bigger;
            cap *= 2;
        }
    }
    if (ferror(fp)) {
        free(buf);
        fclose(fp);
        ismpc_errmsg(err, errlen, "%s: read error", path);
        return ISMPC_ERR_UNSUPPORTED;
    }
    fclose(fp);
    buf[len] = '\0';
    if (strlen(buf) != len) {
        free(buf);
        ismpc_errmsg(err, errlen, "%s: not a text file (contains a NUL byte)", path);
        return ISMPC_ERR_PARSE;
    }
    *text = buf;
    return ISMPC_OK;
}

int ismpc_qp_file_read(const char *path, ismpc_qp_file_t *out, char *err, size_t errlen)
{
    reader_t r;
    long n = 0, meq = 0, min = 0, version;
    size_t total;
    double *s;
    char msg[160], b[36], *end;
    int rc;

    if (out != NULL) {
        memset(out, 0, sizeof(*out));
    }
    if (path == NULL || out == NULL) {
        ismpc_errmsg(err, errlen, "ismpc_qp_file_read: NULL argument");
        return ISMPC_ERR_ARG;
    }
    memset(&r, 0, sizeof(r));
    r.path = path;
    r.line = 1;
    r.err = err;
    r.errlen = errlen;
    rc = load_text(path, &r.text, err, errlen);
    if (rc != ISMPC_OK) {
        return rc;
    }
    r.pos = r.text;

    /* header */
    if (!next_token(&r) || strcmp(r.tok, "ismpc-qp") != 0) {
        snprintf(msg, sizeof(msg), "wrong header: expected 'ismpc-qp 1', found '%s'",
                 r.tok != NULL ? short_tok(r.tok, b, sizeof(b)) : "end of file");
        rc = parse_error(&r, "header", msg);
        goto done;
    }
    if (!next_token(&r)) {
        rc = parse_error(&r, "header", "missing version after 'ismpc-qp'");
        goto done;
    }
    version = strtol(r.tok, &end, 10);
    if (end == r.tok || *end != '\0' || version != 1) {
        snprintf(msg, sizeof(msg), "unsupported version '%s' (this reader knows version 1)",
                 short_tok(r.tok, b, sizeof(b)));
        rc = parse_error(&r, "header", msg);
        goto done;
    }

    /* dims */
    if ((rc = expect_keyword(&r, "dims")) != ISMPC_OK || (rc = parse_count(&r, "n", &n)) != ISMPC_OK
        || (rc = parse_count(&r, "meq", &meq)) != ISMPC_OK
        || (rc = parse_count(&r, "min", &min)) != ISMPC_OK) {
        goto done;
    }
    if (n < 1) {
        rc = parse_error(&r, "dims", "n must be at least 1");
        goto done;
    }
    r.n = n;
    r.meq = meq;
    r.min = min;
    r.section = "dims";
    r.count = 3;

    total = (size_t)n * (size_t)n + (size_t)n + (size_t)meq * (size_t)n + (size_t)meq
            + (size_t)min * (size_t)n + 2u * (size_t)min;
    s = malloc(total * sizeof(double));
    if (s == NULL) {
        ismpc_errmsg(err, errlen, "%s: out of memory for dims %ld %ld %ld", path, n, meq, min);
        rc = ISMPC_ERR_MEMORY;
        goto done;
    }
    out->storage = s;
    out->prob.dims.n = (int)n;
    out->prob.dims.meq = (int)meq;
    out->prob.dims.min = (int)min;
    out->prob.H = s;
    out->prob.f = s + n * n;
    out->prob.Aeq = meq > 0 ? s + n * n + n : NULL;
    out->prob.beq = meq > 0 ? s + n * n + n + meq * n : NULL;
    out->prob.A = min > 0 ? s + n * n + n + meq * n + meq : NULL;
    out->prob.lb = min > 0 ? s + n * n + n + meq * n + meq + min * n : NULL;
    out->prob.ub = min > 0 ? s + n * n + n + meq * n + meq + min * n + min : NULL;
    {
        double *H = s, *f = s + n * n, *Aeq = f + n, *beq = Aeq + meq * n, *A = beq + meq;
        double *lb = A + min * n, *ub = lb + min;
        if ((rc = parse_section(&r, "H", H, n * n)) != ISMPC_OK
            || (rc = parse_section(&r, "f", f, n)) != ISMPC_OK
            || (rc = parse_section(&r, "Aeq", Aeq, meq * n)) != ISMPC_OK
            || (rc = parse_section(&r, "beq", beq, meq)) != ISMPC_OK
            || (rc = parse_section(&r, "A", A, min * n)) != ISMPC_OK
            || (rc = parse_section(&r, "lb", lb, min)) != ISMPC_OK
            || (rc = parse_section(&r, "ub", ub, min)) != ISMPC_OK) {
            goto done;
        }
    }
    if (next_token(&r)) {
        if (is_number(r.tok)) {
            rc = too_many_numbers(&r, NULL);
            goto done;
        }
        snprintf(msg, sizeof(msg), "trailing garbage after the last section: '%s'",
                 short_tok(r.tok, b, sizeof(b)));
        rc = parse_error(&r, "ub", msg);
        goto done;
    }
    rc = ISMPC_OK;

done:
    free(r.text);
    if (rc != ISMPC_OK) {
        ismpc_qp_file_free(out);
    }
    return rc;
}

void ismpc_qp_file_free(ismpc_qp_file_t *f)
{
    if (f == NULL) {
        return;
    }
    free(f->storage);
    memset(f, 0, sizeof(*f));
}
