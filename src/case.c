/* tmfreq: reading a case file into a model (see case.h and docs/case-format.md).
 *
 * The file is read line by line by hand, with a bounded buffer (getline
 * would grow without limit on a file with no newline), so that the 1-based
 * line number is always known, and each line is fed to libcsv in strict mode, then closed
 * with csv_fini: a quoted field cannot span lines.  Records are checked as
 * they come (syntax, numbers, names, duplicates, repeated singletons); the
 * references between records (link -> joints, material, section; drive ->
 * link, joint; ground, slider, spring -> joint) may point forward, so they
 * are kept and resolved in file order once the whole file is read.  Last,
 * tf_model_finalize checks the whole model and derives its topology.
 *
 * Decisions beyond the contract:
 *   - a row whose fields are all empty (",,," from a spreadsheet) is blank;
 *   - trailing empty fields are dropped before the fields are counted, so a
 *     spreadsheet's padding is harmless; an empty field before a non-empty
 *     one still counts;
 *   - a comment is a row whose first non-blank character is '#', or whose
 *     first (quoted) field starts with '#'; a comment need not be valid CSV;
 *   - a UTF-8 byte order mark at the start of the file is skipped;
 *   - NUL bytes, a carriage return inside a line, and lines longer than
 *     TF_CASE_MAX_LINE bytes are errors (binary data, not a case);
 *   - a joint listed as ground twice is a warning, not an error;
 *   - a second slider or spring record for the same joint is an error;
 *   - a drive stiffness of zero is allowed (a crank free to turn);
 *   - numbers use only the characters 0-9 + - . e E; an overflow or an
 *     underflow (ERANGE from strtod) is an error;
 *   - `modes` is at most TF_CASE_MAX_MODES.
 */
#include "tmfreq/case.h"
#include "tmfreq/limits.h"
#include "const.h"

#include <csv.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TF_CASE_MAX_LINE ((size_t)1 << 20) /* bytes per line, newline excluded */
#define TF_CASE_MAX_MODES TF_LIMIT_MODES

/* ---- input source: a FILE or a string ------------------------------------- */

typedef struct {
    FILE *fp;          /* NULL: read from text */
    const char *text;
    size_t len, pos;
} source;

static int src_getc(source *s)
{
    if (s->fp)
        return getc(s->fp);
    return s->pos < s->len ? (unsigned char)s->text[s->pos++] : EOF;
}

enum { LINE_OK, LINE_EOF, LINE_TOO_LONG, LINE_NOMEM, LINE_IOERR };

/* Read one line without its '\n' into *buf (not NUL-terminated; *len bytes,
 * NUL bytes included).  LINE_EOF only when nothing at all was read. */
static int read_line(source *s, char **buf, size_t *cap, size_t *len)
{
    int c;
    size_t n = 0;

    for (;;) {
        c = src_getc(s);
        if (c == EOF || c == '\n')
            break;
        if (n == TF_CASE_MAX_LINE)
            return LINE_TOO_LONG;
        if (n == *cap) {
            size_t nc = *cap ? 2 * *cap : 256;
            char *nb;
            if (nc > TF_CASE_MAX_LINE)
                nc = TF_CASE_MAX_LINE;
            nb = realloc(*buf, nc);
            if (!nb)
                return LINE_NOMEM;
            *buf = nb;
            *cap = nc;
        }
        (*buf)[n++] = (char)c;
    }
    *len = n;
    if (c == EOF) {
        if (s->fp && ferror(s->fp))
            return LINE_IOERR;
        if (n == 0)
            return LINE_EOF;
    }
    return LINE_OK;
}

/* ---- small helpers ---------------------------------------------------------- */

/* Copy s for a message: printable ASCII kept, other bytes as \xHH, at most
 * about 60 characters (then "...").  Returns out. */
static const char *esc(char *out, size_t outsz, const char *s)
{
    static const char hex[] = "0123456789abcdef";
    size_t o = 0;
    const size_t lim = outsz < 64 ? outsz : 64;

    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (o + 8 >= lim) {
            memcpy(out + o, "...", 4);
            return out;
        }
        if (c >= 0x20 && c < 0x7f) {
            out[o++] = (char)c;
        } else {
            out[o++] = '\\';
            out[o++] = 'x';
            out[o++] = hex[c >> 4];
            out[o++] = hex[c & 15];
        }
    }
    out[o] = '\0';
    return out;
}

#define ESC_SZ 64

static int is_blank(char c) { return c == ' ' || c == '\t'; }

static int valid_name(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++) {
        char c = *s;
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
              c == '-'))
            return 0;
    }
    return 1;
}

/* Make room for one more element in *arr (capacity *cap, n in use). */
static int grow(void **arr, size_t *cap, size_t n, size_t elsize)
{
    size_t nc;
    void *p;
    if (n < *cap)
        return 0;
    nc = *cap ? *cap : 8;
    if (nc > SIZE_MAX / 2 / elsize)
        return -1;
    nc *= 2;
    p = realloc(*arr, nc * elsize);
    if (!p)
        return -1;
    *arr = p;
    *cap = nc;
    return 0;
}

/* ---- name index: open addressing hash, names owned by the model ----------- */

typedef struct {
    const char *key;
    size_t val;
} hent;

typedef struct {
    hent *e;
    size_t cap, n; /* cap a power of two */
} htab;

static size_t hash_str(const char *s)
{
    uint64_t h = 1469598103934665603u; /* FNV-1a */
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211u;
    }
    return (size_t)h;
}

static size_t ht_find(const htab *h, const char *key)
{
    size_t i;
    if (!h->cap)
        return TF_NONE;
    for (i = hash_str(key) & (h->cap - 1); h->e[i].key; i = (i + 1) & (h->cap - 1))
        if (strcmp(h->e[i].key, key) == 0)
            return h->e[i].val;
    return TF_NONE;
}

static void ht_insert(hent *e, size_t cap, const char *key, size_t val)
{
    size_t i;
    for (i = hash_str(key) & (cap - 1); e[i].key; i = (i + 1) & (cap - 1))
        ;
    e[i].key = key;
    e[i].val = val;
}

/* key must outlive the table (it is a name owned by the model) */
static int ht_put(htab *h, const char *key, size_t val)
{
    if (2 * (h->n + 1) > h->cap) {
        size_t nc = h->cap ? 2 * h->cap : 16;
        hent *ne;
        if (nc > SIZE_MAX / sizeof *ne)
            return -1;
        ne = calloc(nc, sizeof *ne);
        if (!ne)
            return -1;
        for (size_t i = 0; i < h->cap; i++)
            if (h->e[i].key)
                ht_insert(ne, nc, h->e[i].key, h->e[i].val);
        free(h->e);
        h->e = ne;
        h->cap = nc;
    }
    ht_insert(h->e, h->cap, key, val);
    h->n++;
    return 0;
}

/* ---- reader state ------------------------------------------------------------ */

typedef enum { DEF_LINK, DEF_DRIVE, DEF_GROUND, DEF_SLIDER, DEF_SPRING, DEF_LOAD, DEF_PIVOT, DEF_TILT } def_kind;

/* A record whose references are resolved after the whole file is read. */
typedef struct {
    def_kind kind;
    long line;
    size_t idx;      /* DEF_LINK: link index */
    char *name[4];   /* referenced names (owned) */
    double v[3];     /* DEF_SLIDER: angle; DEF_SPRING: kx, ky, kt; DEF_LOAD: Fx, Fy, M; DEF_TILT: k, k2 */
    long double ve;  /* DEF_SLIDER: the angle in long double */
    int has_kt;
} deferred;

typedef struct {
    tf_model *m;
    size_t cap_mat, cap_sec, cap_joint, cap_link;
    htab h_mat, h_sec, h_joint, h_link;
    deferred *def;
    size_t ndef, cap_def;
    long title_line;
} reader;

/* fields of one row, trimmed and NUL-terminated copies */
typedef struct {
    char **f;
    size_t n, cap;
    size_t nrow;
    int nomem;
} row;

static void on_field(void *s, size_t len, void *data)
{
    row *r = data;
    const char *p = s;
    char *c;

    if (r->nomem)
        return;
    while (len > 0 && is_blank(p[0])) {
        p++;
        len--;
    }
    while (len > 0 && is_blank(p[len - 1]))
        len--;
    if (grow((void **)&r->f, &r->cap, r->n, sizeof *r->f) != 0 || !(c = malloc(len + 1))) {
        r->nomem = 1;
        return;
    }
    if (len > 0)
        memcpy(c, p, len);
    c[len] = '\0';
    r->f[r->n++] = c;
}

static void on_row(int c, void *data)
{
    row *r = data;
    (void)c;
    r->nrow++;
}

static void row_clear(row *r)
{
    for (size_t i = 0; i < r->n; i++)
        free(r->f[i]);
    r->n = 0;
    r->nrow = 0;
    r->nomem = 0;
}

static tf_status nomem(tf_diag *d, long line) { return tf_diag_set(d, TF_ERR_NOMEM, line, "out of memory"); }

/* ---- fields -------------------------------------------------------------------- */

/* A decimal number: optional sign, digits with an optional point, optional
 * exponent.  No inf, nan, hexadecimal; overflow and underflow are errors. */
static tf_status get_num(const char *f, const char *ctx, const char *what, long line, tf_diag *d, double *out)
{
    char e1[ESC_SZ];
    char *end;
    double v;

    if (!*f)
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: %s is missing", ctx, what);
    for (const char *p = f; *p; p++)
        if (!((*p >= '0' && *p <= '9') || *p == '.' || *p == '+' || *p == '-' || *p == 'e' || *p == 'E'))
            goto notnum;
    errno = 0;
    v = strtod(f, &end);
    if (end == f || *end != '\0')
        goto notnum;
    if (errno == ERANGE || !isfinite(v))
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: %s '%s' is out of the range of a double", ctx, what,
                           esc(e1, sizeof e1, f));
    *out = v;
    return TF_OK;
notnum:
    return tf_diag_set(d, TF_ERR_CASE, line, "%s: %s '%s' is not a (finite, decimal) number", ctx, what,
                       esc(e1, sizeof e1, f));
}

/* get_num, and the same decimal rounded to long double (*oute): geometry and
 * crank angles, which near a dead centre need more than a double's digits. */
static tf_status get_num_e(const char *f, const char *ctx, const char *what, long line, tf_diag *d, double *out,
                           long double *oute)
{
    tf_status st = get_num(f, ctx, what, line, d, out);
    if (st == TF_OK) {
        long double v = strtold(f, NULL);
        *oute = (double)v == *out ? v : (long double)*out; /* a double rounding of its own */
    }
    return st;
}

static tf_status get_pos(const char *f, const char *ctx, const char *what, long line, tf_diag *d, double *out)
{
    char e1[ESC_SZ];
    tf_status st = get_num(f, ctx, what, line, d, out);
    if (st == TF_OK && !(*out > 0))
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: %s must be positive, got %s", ctx, what, esc(e1, sizeof e1, f));
    return st;
}

static tf_status get_nonneg(const char *f, const char *ctx, const char *what, long line, tf_diag *d, double *out)
{
    char e1[ESC_SZ];
    tf_status st = get_num(f, ctx, what, line, d, out);
    if (st == TF_OK && *out < 0)
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: %s must not be negative, got %s", ctx, what,
                           esc(e1, sizeof e1, f));
    if (st == TF_OK && *out == 0)
        *out = 0.0; /* no -0 */
    return st;
}

/* optional field: absent or empty leaves *out and returns 0 in *has */
static tf_status opt_num(char **f, size_t n, size_t i, tf_status (*get)(const char *, const char *, const char *, long,
                                                                         tf_diag *, double *),
                         const char *ctx, const char *what, long line, tf_diag *d, double *out, int *has)
{
    *has = 0;
    if (i >= n || !*f[i])
        return TF_OK;
    *has = 1;
    return get(f[i], ctx, what, line, d, out);
}

static tf_status check_name(const char *f, const char *ctx, const char *what, long line, tf_diag *d)
{
    char e1[ESC_SZ];
    if (!*f)
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: %s is missing", ctx, what);
    if (!valid_name(f))
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: invalid %s '%s' (names use only letters, digits, '_', '.', '-')",
                           ctx, what, esc(e1, sizeof e1, f));
    return TF_OK;
}

/* "joint 'A'" for messages; the name is valid (checked) */
static const char *ctx_of(char *buf, size_t sz, const char *rec, const char *name)
{
    char e1[ESC_SZ];
    snprintf(buf, sz, "%s '%s'", rec, esc(e1, sizeof e1, name));
    return buf;
}

static tf_status add_deferred(reader *r, def_kind kind, long line, deferred **out, tf_diag *d)
{
    deferred *x;
    if (grow((void **)&r->def, &r->cap_def, r->ndef, sizeof *r->def) != 0)
        return nomem(d, line);
    x = &r->def[r->ndef++];
    memset(x, 0, sizeof *x);
    x->kind = kind;
    x->line = line;
    *out = x;
    return TF_OK;
}

static tf_status set_def_name(deferred *x, size_t i, const char *s, long line, tf_diag *d)
{
    x->name[i] = strdup(s);
    return x->name[i] ? TF_OK : nomem(d, line);
}

/* ---- records ------------------------------------------------------------------ */

typedef tf_status (*rec_fn)(reader *r, char **f, size_t n, long line, tf_diag *d);

static tf_status rec_title(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    size_t len = 0, o = 0;
    char *t;

    if (r->m->title)
        return tf_diag_set(d, TF_ERR_CASE, line, "second title record (the first is on line %ld)", r->title_line);
    for (size_t i = 0; i < n; i++) {
        size_t fl = strlen(f[i]) + 2;
        if (len > SIZE_MAX - fl)
            return nomem(d, line);
        len += fl;
    }
    t = malloc(len + 1);
    if (!t)
        return nomem(d, line);
    for (size_t i = 0; i < n; i++) {
        size_t fl = strlen(f[i]);
        if (i > 0) {
            t[o++] = ',';
            t[o++] = ' ';
        }
        memcpy(t + o, f[i], fl);
        o += fl;
    }
    t[o] = '\0';
    r->m->title = t;
    r->title_line = line;
    return TF_OK;
}

static tf_status rec_material(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_material a;
    tf_status st;
    size_t prev;

    memset(&a, 0, sizeof a);
    if ((st = check_name(f[0], "material", "NAME", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, sizeof ctx, "material", f[0]);
    if ((prev = ht_find(&r->h_mat, f[0])) != TF_NONE)
        return tf_diag_set(d, TF_ERR_CASE, line, "duplicate material '%s' (first defined on line %ld)", f[0],
                           r->m->mat[prev].line);
    if ((st = get_pos(f[1], ctx, "E", line, d, &a.E)) != TF_OK ||
        (st = get_pos(f[2], ctx, "rho", line, d, &a.rho)) != TF_OK ||
        (st = opt_num(f, n, 3, get_pos, ctx, "G", line, d, &a.G, &a.has_G)) != TF_OK)
        return st;
    a.line = line;
    if (grow((void **)&r->m->mat, &r->cap_mat, r->m->nmat, sizeof a) != 0 || !(a.name = strdup(f[0])))
        return nomem(d, line);
    r->m->mat[r->m->nmat] = a;
    if (ht_put(&r->h_mat, a.name, r->m->nmat) != 0) {
        free(a.name);
        return nomem(d, line);
    }
    r->m->nmat++;
    return TF_OK;
}

/* Store section s (its name f0 checked and not yet defined) in the model. */
static tf_status section_store(reader *r, tf_section *s, const char *name, long line, tf_diag *d)
{
    s->line = line;
    if (grow((void **)&r->m->sec, &r->cap_sec, r->m->nsec, sizeof *s) != 0 || !(s->name = strdup(name)))
        return nomem(d, line);
    r->m->sec[r->m->nsec] = *s;
    if (ht_put(&r->h_sec, s->name, r->m->nsec) != 0) {
        free(s->name);
        return nomem(d, line);
    }
    r->m->nsec++;
    return TF_OK;
}

/* The name of a section record (section, rect, round, tube): valid, not a
 * duplicate; its context for messages into ctx. */
static tf_status section_name(reader *r, const char *f0, const char *rec, char *ctx, size_t ctxsz, long line,
                              tf_diag *d)
{
    tf_status st;
    size_t prev;
    if ((st = check_name(f0, rec, "NAME", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, ctxsz, rec, f0);
    if ((prev = ht_find(&r->h_sec, f0)) != TF_NONE)
        return tf_diag_set(d, TF_ERR_CASE, line, "duplicate section '%s' (first defined on line %ld)", f0,
                           r->m->sec[prev].line);
    return TF_OK;
}

static tf_status rec_section(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_section s;
    tf_status st;
    int has_iy, has_j, has_ip;

    memset(&s, 0, sizeof s);
    if ((st = section_name(r, f[0], "section", ctx, sizeof ctx, line, d)) != TF_OK)
        return st;
    s.k = TF_SHEAR_K_DEFAULT; /* the default shear coefficient (rectangle) */
    if ((st = get_pos(f[1], ctx, "A", line, d, &s.A)) != TF_OK ||
        (st = get_pos(f[2], ctx, "I", line, d, &s.I)) != TF_OK ||
        (st = opt_num(f, n, 3, get_pos, ctx, "k", line, d, &s.k, &s.has_k)) != TF_OK ||
        (st = opt_num(f, n, 4, get_pos, ctx, "Iy", line, d, &s.Iy, &has_iy)) != TF_OK ||
        (st = opt_num(f, n, 5, get_pos, ctx, "J", line, d, &s.J, &has_j)) != TF_OK ||
        (st = opt_num(f, n, 6, get_pos, ctx, "Ip", line, d, &s.Ip, &has_ip)) != TF_OK)
        return st;
    if (has_iy != has_j || (has_ip && !has_iy))
        return tf_diag_set(d, TF_ERR_CASE, line,
                           "%s: the out-of-plane data are Iy and J together (and optionally Ip): %s given without %s",
                           ctx, has_iy ? "Iy" : has_j ? "J" : "Ip", has_iy ? "J" : has_j ? "Iy" : "Iy and J");
    s.has_oop = has_iy;
    if (has_iy && !has_ip)
        s.Ip = s.I + s.Iy;
    return section_store(r, &s, f[0], line, d);
}

/* rect, NAME, h, b [, k]: a solid h x b rectangle, h in the plane. */
static tf_status rec_rect(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_section s;
    tf_status st;
    double h, b;

    memset(&s, 0, sizeof s);
    if ((st = section_name(r, f[0], "rect", ctx, sizeof ctx, line, d)) != TF_OK)
        return st;
    s.k = TF_SHEAR_K_DEFAULT;
    if ((st = get_pos(f[1], ctx, "h", line, d, &h)) != TF_OK || (st = get_pos(f[2], ctx, "b", line, d, &b)) != TF_OK ||
        (st = opt_num(f, n, 3, get_pos, ctx, "k", line, d, &s.k, &s.has_k)) != TF_OK)
        return st;
    s.A = h * b;
    s.I = b * h * h * h / 12.0;
    s.Iy = h * b * b * b / 12.0;
    s.J = tf_section_rect_J(h, b);
    s.Ip = s.I + s.Iy;
    s.has_oop = 1;
    return section_store(r, &s, f[0], line, d);
}

/* round, NAME, d [, k] and tube, NAME, d, t [, k]: circular sections. */
static tf_status circle(reader *r, char **f, size_t n, long line, int tube, tf_diag *d)
{
    char ctx[ESC_SZ + 16], e1[ESC_SZ];
    tf_section s;
    tf_status st;
    double dia, t = 0, di = 0;
    size_t ik = tube ? 3 : 2;

    memset(&s, 0, sizeof s);
    if ((st = section_name(r, f[0], tube ? "tube" : "round", ctx, sizeof ctx, line, d)) != TF_OK)
        return st;
    s.k = TF_SHEAR_K_DEFAULT;
    if ((st = get_pos(f[1], ctx, "d", line, d, &dia)) != TF_OK ||
        (tube && (st = get_pos(f[2], ctx, "t", line, d, &t)) != TF_OK) ||
        (st = opt_num(f, n, ik, get_pos, ctx, "k", line, d, &s.k, &s.has_k)) != TF_OK)
        return st;
    if (tube && !(t <= dia / 2))
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: the wall t = %s is thicker than half the diameter", ctx,
                           esc(e1, sizeof e1, f[2]));
    if (tube)
        di = dia - 2.0 * t;
    s.A = TF_PI / 4.0 * (dia * dia - di * di);
    s.I = TF_PI / 64.0 * (dia * dia * dia * dia - di * di * di * di);
    s.Iy = s.I;
    s.J = s.Ip = 2.0 * s.I;
    s.has_oop = 1;
    return section_store(r, &s, f[0], line, d);
}

static tf_status rec_round(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    return circle(r, f, n, line, 0, d);
}

static tf_status rec_tube(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    return circle(r, f, n, line, 1, d);
}

static tf_status rec_joint(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_joint j;
    tf_status st;
    size_t prev;
    int has;

    memset(&j, 0, sizeof j);
    if ((st = check_name(f[0], "joint", "NAME", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, sizeof ctx, "joint", f[0]);
    if ((prev = ht_find(&r->h_joint, f[0])) != TF_NONE)
        return tf_diag_set(d, TF_ERR_CASE, line, "duplicate joint '%s' (first defined on line %ld)", f[0],
                           r->m->joint[prev].line);
    if ((st = get_num_e(f[1], ctx, "x", line, d, &j.x, &j.xe)) != TF_OK ||
        (st = get_num_e(f[2], ctx, "y", line, d, &j.y, &j.ye)) != TF_OK ||
        (st = opt_num(f, n, 3, get_nonneg, ctx, "mass", line, d, &j.mass, &has)) != TF_OK ||
        (st = opt_num(f, n, 4, get_nonneg, ctx, "inertia", line, d, &j.inertia, &has)) != TF_OK)
        return st;
    j.line = line;
    if (grow((void **)&r->m->joint, &r->cap_joint, r->m->njoint, sizeof j) != 0 || !(j.name = strdup(f[0])))
        return nomem(d, line);
    r->m->joint[r->m->njoint] = j;
    if (ht_put(&r->h_joint, j.name, r->m->njoint) != 0) {
        free(j.name);
        return nomem(d, line);
    }
    r->m->njoint++;
    return TF_OK;
}

static tf_status get_end(const char *f, const char *ctx, const char *what, long line, tf_diag *d, tf_end_kind *out)
{
    char e1[ESC_SZ];
    if (!*f || strcmp(f, "pin") == 0)
        *out = TF_END_PIN;
    else if (strcmp(f, "fixed") == 0)
        *out = TF_END_FIXED;
    else
        return tf_diag_set(d, TF_ERR_CASE, line, "%s: %s must be 'pin' or 'fixed', got '%s'", ctx, what,
                           esc(e1, sizeof e1, f));
    return TF_OK;
}

static tf_status rec_link(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    static const char *const what[4] = {"JOINT_A", "JOINT_B", "MATERIAL", "SECTION"};
    char ctx[ESC_SZ + 16];
    tf_link k;
    tf_status st;
    deferred *x;
    size_t prev;

    memset(&k, 0, sizeof k);
    if ((st = check_name(f[0], "link", "NAME", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, sizeof ctx, "link", f[0]);
    if ((prev = ht_find(&r->h_link, f[0])) != TF_NONE)
        return tf_diag_set(d, TF_ERR_CASE, line, "duplicate link '%s' (first defined on line %ld)", f[0],
                           r->m->link[prev].line);
    for (size_t i = 0; i < 4; i++)
        if ((st = check_name(f[1 + i], ctx, what[i], line, d)) != TF_OK)
            return st;
    if (strcmp(f[1], f[2]) == 0)
        return tf_diag_set(d, TF_ERR_CASE, line, "link '%s' goes from joint '%s' to itself", f[0], f[1]);
    if ((st = get_end(n > 5 ? f[5] : "", ctx, "END_A", line, d, &k.end[0])) != TF_OK ||
        (st = get_end(n > 6 ? f[6] : "", ctx, "END_B", line, d, &k.end[1])) != TF_OK)
        return st;
    k.joint[0] = k.joint[1] = k.mat = k.sec = TF_NONE;
    k.line = line;
    if (grow((void **)&r->m->link, &r->cap_link, r->m->nlink, sizeof k) != 0 || !(k.name = strdup(f[0])))
        return nomem(d, line);
    r->m->link[r->m->nlink] = k;
    if (ht_put(&r->h_link, k.name, r->m->nlink) != 0) {
        free(k.name);
        return nomem(d, line);
    }
    r->m->nlink++;
    if ((st = add_deferred(r, DEF_LINK, line, &x, d)) != TF_OK)
        return st;
    x->idx = r->m->nlink - 1;
    for (size_t i = 0; i < 4; i++)
        if ((st = set_def_name(x, i, f[1 + i], line, d)) != TF_OK)
            return st;
    return TF_OK;
}

static tf_status rec_drive(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    tf_drive *dr = &r->m->drive;
    tf_status st;
    deferred *x;
    double k = 0;
    int has;

    if (dr->present)
        return tf_diag_set(d, TF_ERR_CASE, line, "second drive record (the first is on line %ld)", dr->line);
    if ((st = check_name(f[0], "drive", "LINK", line, d)) != TF_OK ||
        (st = check_name(f[1], "drive", "JOINT", line, d)) != TF_OK ||
        (st = opt_num(f, n, 2, get_nonneg, "drive", "stiffness", line, d, &k, &has)) != TF_OK)
        return st;
    dr->present = 1;
    dr->link = dr->joint = dr->end = TF_NONE;
    dr->has_stiffness = has;
    dr->stiffness = k;
    dr->line = line;
    if ((st = add_deferred(r, DEF_DRIVE, line, &x, d)) != TF_OK || (st = set_def_name(x, 0, f[0], line, d)) != TF_OK ||
        (st = set_def_name(x, 1, f[1], line, d)) != TF_OK)
        return st;
    return TF_OK;
}

/* A list of joint names (ground, pivot). */
static tf_status joint_list(reader *r, char **f, size_t n, long line, const char *rec, def_kind kind, tf_diag *d)
{
    tf_status st;
    deferred *x;

    for (size_t i = 0; i < n; i++) {
        if (!*f[i])
            return tf_diag_set(d, TF_ERR_CASE, line, "%s: empty joint name in field %zu", rec, i + 2);
        if ((st = check_name(f[i], rec, "JOINT", line, d)) != TF_OK)
            return st;
    }
    for (size_t i = 0; i < n; i++)
        if ((st = add_deferred(r, kind, line, &x, d)) != TF_OK ||
            (st = set_def_name(x, 0, f[i], line, d)) != TF_OK)
            return st;
    return TF_OK;
}

static tf_status rec_ground(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    return joint_list(r, f, n, line, "ground", DEF_GROUND, d);
}

static tf_status rec_pivot(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    return joint_list(r, f, n, line, "pivot", DEF_PIVOT, d);
}

static tf_status rec_slider(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_status st;
    deferred *x;
    double a;
    long double ae;

    (void)n;
    if ((st = check_name(f[0], "slider", "JOINT", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, sizeof ctx, "slider", f[0]);
    if ((st = get_num_e(f[1], ctx, "guide_angle", line, d, &a, &ae)) != TF_OK)
        return st;
    if ((st = add_deferred(r, DEF_SLIDER, line, &x, d)) != TF_OK || (st = set_def_name(x, 0, f[0], line, d)) != TF_OK)
        return st;
    x->v[0] = a;
    x->ve = ae;
    return TF_OK;
}

static tf_status rec_spring(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_status st;
    deferred *x;
    double kx, ky, kt = 0;
    int has;

    if ((st = check_name(f[0], "spring", "JOINT", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, sizeof ctx, "spring", f[0]);
    if ((st = get_nonneg(f[1], ctx, "kx", line, d, &kx)) != TF_OK ||
        (st = get_nonneg(f[2], ctx, "ky", line, d, &ky)) != TF_OK ||
        (st = opt_num(f, n, 3, get_nonneg, ctx, "kt", line, d, &kt, &has)) != TF_OK)
        return st;
    if ((st = add_deferred(r, DEF_SPRING, line, &x, d)) != TF_OK || (st = set_def_name(x, 0, f[0], line, d)) != TF_OK)
        return st;
    x->v[0] = kx;
    x->v[1] = ky;
    x->v[2] = kt;
    x->has_kt = has;
    return TF_OK;
}

static tf_status rec_tilt(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_status st;
    deferred *x;
    double k, k2 = 0;
    int has;

    if ((st = check_name(f[0], "tilt", "JOINT", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, sizeof ctx, "tilt", f[0]);
    if ((st = get_pos(f[1], ctx, "k", line, d, &k)) != TF_OK ||
        (st = opt_num(f, n, 2, get_pos, ctx, "k2", line, d, &k2, &has)) != TF_OK)
        return st;
    if ((st = add_deferred(r, DEF_TILT, line, &x, d)) != TF_OK || (st = set_def_name(x, 0, f[0], line, d)) != TF_OK)
        return st;
    x->v[0] = k;
    x->v[1] = has ? k2 : k;
    return TF_OK;
}

static tf_status rec_angle(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    tf_status st;
    double a;
    long double ae;

    (void)n;
    if (r->m->has_angle)
        return tf_diag_set(d, TF_ERR_CASE, line, "second angle record (the first is on line %ld)", r->m->angle_line);
    if ((st = get_num_e(f[0], "angle", "DEG", line, d, &a, &ae)) != TF_OK)
        return st;
    r->m->has_angle = 1;
    r->m->angle_deg = a;
    r->m->angle_deg_e = ae;
    r->m->angle_line = line;
    return TF_OK;
}

static tf_status rec_sweep(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char e1[ESC_SZ];
    tf_status st;
    double from, to, step;
    long double frome, toe, stepe;

    (void)n;
    if (r->m->has_sweep)
        return tf_diag_set(d, TF_ERR_CASE, line, "second sweep record (the first is on line %ld)", r->m->sweep_line);
    if ((st = get_num_e(f[0], "sweep", "FROM", line, d, &from, &frome)) != TF_OK ||
        (st = get_num_e(f[1], "sweep", "TO", line, d, &to, &toe)) != TF_OK ||
        (st = get_num_e(f[2], "sweep", "STEP", line, d, &step, &stepe)) != TF_OK)
        return st;
    if (step == 0)
        return tf_diag_set(d, TF_ERR_CASE, line, "sweep: STEP must not be zero");
    if ((to > from && step < 0) || (to < from && step > 0))
        return tf_diag_set(d, TF_ERR_CASE, line, "sweep: STEP %s moves away from TO (FROM %g, TO %g)",
                           esc(e1, sizeof e1, f[2]), from, to);
    r->m->has_sweep = 1;
    r->m->sweep_from = from;
    r->m->sweep_to = to;
    r->m->sweep_step = step;
    r->m->sweep_from_e = frome;
    r->m->sweep_to_e = toe;
    r->m->sweep_step_e = stepe;
    r->m->sweep_line = line;
    return TF_OK;
}

static tf_status rec_modes(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char e1[ESC_SZ];
    unsigned long long v;
    char *end;

    (void)n;
    if (r->m->has_modes)
        return tf_diag_set(d, TF_ERR_CASE, line, "second modes record (the first is on line %ld)", r->m->modes_line);
    if (!*f[0])
        return tf_diag_set(d, TF_ERR_CASE, line, "modes: N is missing");
    for (const char *p = f[0]; *p; p++)
        if (*p < '0' || *p > '9')
            return tf_diag_set(d, TF_ERR_CASE, line, "modes: N '%s' is not a positive integer",
                               esc(e1, sizeof e1, f[0]));
    errno = 0;
    v = strtoull(f[0], &end, 10);
    if (errno == ERANGE || v > TF_CASE_MAX_MODES)
        return tf_diag_set(d, TF_ERR_CASE, line, "modes: N '%s' is too large (at most %d)", esc(e1, sizeof e1, f[0]),
                           TF_CASE_MAX_MODES);
    if (v == 0)
        return tf_diag_set(d, TF_ERR_CASE, line, "modes: N must be a positive integer, got 0");
    r->m->has_modes = 1;
    r->m->modes = (size_t)v;
    r->m->modes_line = line;
    return TF_OK;
}

static tf_status rec_speed(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    tf_status st;
    double v;

    (void)n;
    if (r->m->has_speed)
        return tf_diag_set(d, TF_ERR_CASE, line, "second speed record (the first is on line %ld)", r->m->speed_line);
    if ((st = get_nonneg(f[0], "speed", "RPM", line, d, &v)) != TF_OK)
        return st;
    r->m->has_speed = 1;
    r->m->speed_rpm = v;
    r->m->speed_line = line;
    return TF_OK;
}

static tf_status rec_gravity(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    tf_status st;
    double gx, gy;

    (void)n;
    if (r->m->has_gravity)
        return tf_diag_set(d, TF_ERR_CASE, line, "second gravity record (the first is on line %ld)",
                           r->m->gravity_line);
    if ((st = get_num(f[0], "gravity", "gx", line, d, &gx)) != TF_OK ||
        (st = get_num(f[1], "gravity", "gy", line, d, &gy)) != TF_OK)
        return st;
    r->m->has_gravity = 1;
    r->m->gravity[0] = gx;
    r->m->gravity[1] = gy;
    r->m->gravity_line = line;
    return TF_OK;
}

static tf_status rec_load(reader *r, char **f, size_t n, long line, tf_diag *d)
{
    char ctx[ESC_SZ + 16];
    tf_status st;
    deferred *x;
    double fx, fy, mz = 0;
    int has;

    if ((st = check_name(f[0], "load", "JOINT", line, d)) != TF_OK)
        return st;
    ctx_of(ctx, sizeof ctx, "load", f[0]);
    if ((st = get_num(f[1], ctx, "Fx", line, d, &fx)) != TF_OK ||
        (st = get_num(f[2], ctx, "Fy", line, d, &fy)) != TF_OK ||
        (st = opt_num(f, n, 3, get_num, ctx, "M", line, d, &mz, &has)) != TF_OK)
        return st;
    if ((st = add_deferred(r, DEF_LOAD, line, &x, d)) != TF_OK || (st = set_def_name(x, 0, f[0], line, d)) != TF_OK)
        return st;
    x->v[0] = fx;
    x->v[1] = fy;
    x->v[2] = mz;
    return TF_OK;
}

static const struct {
    const char *name;
    size_t min, max;   /* fields after the record type */
    const char *sig;
    rec_fn fn;
} records[] = {
    {"title", 1, SIZE_MAX, "TEXT ...", rec_title},
    {"material", 3, 4, "NAME, E, rho [, G]", rec_material},
    {"section", 3, 7, "NAME, A, I [, k [, Iy, J [, Ip]]]", rec_section},
    {"rect", 3, 4, "NAME, h, b [, k]", rec_rect},
    {"round", 2, 3, "NAME, d [, k]", rec_round},
    {"tube", 3, 4, "NAME, d, t [, k]", rec_tube},
    {"joint", 3, 5, "NAME, x, y [, mass [, inertia]]", rec_joint},
    {"ground", 1, SIZE_MAX, "JOINT [, JOINT ...]", rec_ground},
    {"link", 5, 7, "NAME, JOINT_A, JOINT_B, MATERIAL, SECTION [, END_A [, END_B]]", rec_link},
    {"drive", 2, 3, "LINK, JOINT [, stiffness]", rec_drive},
    {"slider", 2, 2, "JOINT, guide_angle", rec_slider},
    {"spring", 3, 4, "JOINT, kx, ky [, kt]", rec_spring},
    {"angle", 1, 1, "DEG", rec_angle},
    {"sweep", 3, 3, "FROM, TO, STEP", rec_sweep},
    {"modes", 1, 1, "N", rec_modes},
    {"speed", 1, 1, "RPM", rec_speed},
    {"gravity", 2, 2, "gx, gy", rec_gravity},
    {"load", 3, 4, "JOINT, Fx, Fy [, M]", rec_load},
    {"pivot", 1, SIZE_MAX, "JOINT [, JOINT ...]", rec_pivot},
    {"tilt", 2, 3, "JOINT, k [, k2]", rec_tilt},
};

static tf_status do_record(reader *r, row *w, long line, tf_diag *d)
{
    char e1[ESC_SZ];
    size_t n = w->n;

    while (n > 0 && !*w->f[n - 1])
        n--; /* trailing empty fields are absent */
    if (n == 0 || w->f[0][0] == '#')
        return TF_OK; /* blank row or comment */
    for (size_t i = 0; i < sizeof records / sizeof records[0]; i++) {
        if (strcmp(w->f[0], records[i].name) != 0)
            continue;
        if (n - 1 < records[i].min || n - 1 > records[i].max)
            return tf_diag_set(d, TF_ERR_CASE, line, "wrong number of fields: %s record has %zu, expected %s, %s",
                               records[i].name, n - 1, records[i].name, records[i].sig);
        return records[i].fn(r, w->f + 1, n - 1, line, d);
    }
    if (!*w->f[0])
        return tf_diag_set(d, TF_ERR_CASE, line, "unknown record: the first field (record type) is empty");
    if (w->n == 1 && (strchr(w->f[0], ';') || strchr(w->f[0], '\t')))
        return tf_diag_set(d, TF_ERR_CASE, line,
                           "fields are separated by commas (this line separates them with %s)",
                           strchr(w->f[0], ';') ? "semicolons" : "tabs");
    return tf_diag_set(d, TF_ERR_CASE, line,
                       "unknown record '%s' (expected title, material, section, joint, ground, link, drive, "
                       "slider, spring, angle, sweep, modes, speed, gravity, load, pivot, rect, round, tube or tilt)",
                       esc(e1, sizeof e1, w->f[0]));
}

/* ---- resolving references ------------------------------------------------------ */

static tf_status resolve(reader *r, tf_diag *d)
{
    tf_model *m = r->m;
    char e1[ESC_SZ], e2[ESC_SZ];
    tf_status st;

    for (size_t i = 0; i < r->ndef; i++) {
        deferred *x = &r->def[i];
        size_t j = TF_NONE;

        if (x->kind != DEF_LINK && x->kind != DEF_DRIVE) {
            static const char *const rec[] = {"", "", "ground", "slider", "spring", "load", "pivot", "tilt"};
            j = ht_find(&r->h_joint, x->name[0]);
            if (j == TF_NONE)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "unknown joint '%s' in %s", esc(e1, sizeof e1, x->name[0]),
                                   rec[x->kind]);
        }
        switch (x->kind) {
        case DEF_LINK: {
            tf_link *k = &m->link[x->idx];
            esc(e2, sizeof e2, k->name);
            for (size_t e = 0; e < 2; e++) {
                k->joint[e] = ht_find(&r->h_joint, x->name[e]);
                if (k->joint[e] == TF_NONE)
                    return tf_diag_set(d, TF_ERR_CASE, x->line, "unknown joint '%s' in link '%s'",
                                       esc(e1, sizeof e1, x->name[e]), e2);
            }
            k->mat = ht_find(&r->h_mat, x->name[2]);
            if (k->mat == TF_NONE)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "unknown material '%s' in link '%s'",
                                   esc(e1, sizeof e1, x->name[2]), e2);
            k->sec = ht_find(&r->h_sec, x->name[3]);
            if (k->sec == TF_NONE)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "unknown section '%s' in link '%s'",
                                   esc(e1, sizeof e1, x->name[3]), e2);
            break;
        }
        case DEF_DRIVE:
            m->drive.link = ht_find(&r->h_link, x->name[0]);
            if (m->drive.link == TF_NONE)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "unknown link '%s' in drive", esc(e1, sizeof e1, x->name[0]));
            m->drive.joint = ht_find(&r->h_joint, x->name[1]);
            if (m->drive.joint == TF_NONE)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "unknown joint '%s' in drive",
                                   esc(e1, sizeof e1, x->name[1]));
            break;
        case DEF_GROUND:
            if (m->joint[j].ground) {
                st = tf_model_warn(m, x->line, "joint '%s' is listed as ground twice (lines %ld and %ld)",
                                   m->joint[j].name, m->joint[j].ground_line, x->line);
                if (st != TF_OK)
                    return nomem(d, x->line);
            } else {
                m->joint[j].ground = 1;
                m->joint[j].ground_line = x->line;
            }
            break;
        case DEF_SLIDER:
            if (m->joint[j].slider)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "second slider record for joint '%s' (the first is on line %ld)",
                                   m->joint[j].name, m->joint[j].slider_line);
            m->joint[j].slider = 1;
            m->joint[j].guide_deg = x->v[0];
            m->joint[j].guide_deg_e = x->ve;
            m->joint[j].slider_line = x->line;
            break;
        case DEF_SPRING:
            if (m->joint[j].has_spring)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "second spring record for joint '%s' (the first is on line %ld)",
                                   m->joint[j].name, m->joint[j].spring_line);
            m->joint[j].has_spring = 1;
            m->joint[j].kx = x->v[0];
            m->joint[j].ky = x->v[1];
            m->joint[j].kt = x->v[2];
            m->joint[j].spring_line = x->line;
            break;
        case DEF_PIVOT:
            if (m->joint[j].pivot)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "second pivot record for joint '%s' (the first is on line %ld)",
                                   m->joint[j].name, m->joint[j].pivot_line);
            m->joint[j].pivot = 1;
            m->joint[j].pivot_line = x->line;
            break;
        case DEF_TILT:
            if (m->joint[j].has_tilt)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "second tilt record for joint '%s' (the first is on line %ld)",
                                   m->joint[j].name, m->joint[j].tilt_line);
            m->joint[j].has_tilt = 1;
            m->joint[j].tilt[0] = x->v[0];
            m->joint[j].tilt[1] = x->v[1];
            m->joint[j].tilt_line = x->line;
            break;
        case DEF_LOAD:
            if (m->joint[j].has_load)
                return tf_diag_set(d, TF_ERR_CASE, x->line, "second load record for joint '%s' (the first is on line %ld)",
                                   m->joint[j].name, m->joint[j].load_line);
            m->joint[j].has_load = 1;
            m->joint[j].load[0] = x->v[0];
            m->joint[j].load[1] = x->v[1];
            m->joint[j].load[2] = x->v[2];
            m->joint[j].load_line = x->line;
            break;
        }
    }
    return TF_OK;
}

/* Warnings in line order (stable). */
typedef struct {
    long line;
    size_t idx;
} wkey;

static int cmp_wkey(const void *a, const void *b)
{
    const wkey *x = a, *y = b;
    if (x->line != y->line)
        return x->line < y->line ? -1 : 1;
    return x->idx < y->idx ? -1 : x->idx > y->idx;
}

static tf_status sort_warnings(tf_model *m)
{
    wkey *k;
    char **w;
    if (m->nwarn < 2)
        return TF_OK;
    k = malloc(m->nwarn * sizeof *k);
    w = malloc(m->nwarn * sizeof *w);
    if (!k || !w) {
        free(k);
        free(w);
        return TF_ERR_NOMEM;
    }
    for (size_t i = 0; i < m->nwarn; i++) {
        k[i].line = m->warn_line[i];
        k[i].idx = i;
    }
    qsort(k, m->nwarn, sizeof *k, cmp_wkey);
    for (size_t i = 0; i < m->nwarn; i++)
        w[i] = m->warn[k[i].idx];
    for (size_t i = 0; i < m->nwarn; i++) {
        m->warn[i] = w[i];
        m->warn_line[i] = k[i].line;
    }
    free(k);
    free(w);
    return TF_OK;
}

/* ---- reading -------------------------------------------------------------------- */

/* One physical line of the file (without its newline): byte-order mark,
 * CRLF, binary data and comments handled, then parsed as CSV into w and
 * turned into a record. */
static tf_status parse_line(struct csv_parser *p, reader *r, row *w, const char *s, size_t len,
                            long line, tf_diag *d)
{
    size_t off = 0, k;
    if (line == 1 && len >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0)
        off = 3; /* UTF-8 byte order mark */
    if (len > off && s[len - 1] == '\r')
        len--; /* CRLF line ending */
    if (memchr(s + off, '\0', len - off))
        return tf_diag_set(d, TF_ERR_CASE, line, "NUL byte in the line: binary data, not a case file");
    for (k = off; k < len && is_blank(s[k]); k++)
        ;
    if (k < len && s[k] == '#')
        return TF_OK; /* comment: need not be valid CSV */
    if (memchr(s + off, '\r', len - off))
        return tf_diag_set(d, TF_ERR_CASE, line, "carriage return inside the line (old Mac line endings?)");
    if (csv_parse(p, s + off, len - off, on_field, on_row, w) != len - off) {
        int e = csv_error(p);
        if (e == CSV_ENOMEM || e == CSV_ETOOBIG)
            return nomem(d, line);
        return tf_diag_set(d, TF_ERR_CASE, line,
                           "unparsable CSV: misplaced quote (quote the whole field, and double a quote "
                           "inside it)");
    }
    if (csv_fini(p, on_field, on_row, w) != 0)
        return tf_diag_set(d, TF_ERR_CASE, line, "unparsable CSV: unterminated quoted field (a field cannot span lines)");
    if (w->nomem)
        return nomem(d, line);
    tf_status st = do_record(r, w, line, d);
    row_clear(w);
    return st;
}

/* Every line of src through parse_line; *line = the last line read. */
static tf_status read_lines(source *src, const char *name, struct csv_parser *p, reader *r, row *w,
                            tf_diag *d)
{
    char *buf = NULL;
    size_t cap = 0, len = 0;
    long line = 0;
    tf_status st = TF_OK;
    for (;;) {
        int rc = read_line(src, &buf, &cap, &len);
        if (rc == LINE_EOF)
            break;
        line++;
        if (rc == LINE_TOO_LONG) {
            st = tf_diag_set(d, TF_ERR_CASE, line, "line is longer than %zu bytes: not a case file", TF_CASE_MAX_LINE);
            break;
        }
        if (rc == LINE_NOMEM) {
            st = nomem(d, line);
            break;
        }
        if (rc == LINE_IOERR) {
            st = tf_diag_set(d, TF_ERR_USAGE, 0, "cannot read '%s': %s", name, strerror(errno));
            break;
        }
        /* no buffer yet after an empty first line */
        if ((st = parse_line(p, r, w, buf ? buf : "", len, line, d)) != TF_OK)
            break;
    }
    free(buf);
    return st;
}

static void reader_clear(reader *r)
{
    for (size_t i = 0; i < r->ndef; i++)
        for (size_t k = 0; k < 4; k++)
            free(r->def[i].name[k]);
    free(r->def);
    free(r->h_mat.e);
    free(r->h_sec.e);
    free(r->h_joint.e);
    free(r->h_link.e);
    tf_model_free(r->m);
}

static tf_status read_source(source *src, const char *name, tf_model **out, tf_diag *d)
{
    struct csv_parser p;
    int parser_ok = 0;
    reader r;
    row w;
    tf_status st = TF_OK;

    memset(&r, 0, sizeof r);
    memset(&w, 0, sizeof w);
    if (!out)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_case_read: no output pointer");
    *out = NULL;
    if (!(r.m = tf_model_alloc())) {
        st = nomem(d, 0);
        goto cleanup;
    }
    if (csv_init(&p, CSV_STRICT | CSV_STRICT_FINI) != 0) {
        st = nomem(d, 0);
        goto cleanup;
    }
    parser_ok = 1;
    if ((st = read_lines(src, name, &p, &r, &w, d)) != TF_OK)
        goto cleanup;
    if ((st = resolve(&r, d)) != TF_OK)
        goto cleanup;
    if ((st = tf_model_finalize(r.m, d)) != TF_OK)
        goto cleanup;
    if (sort_warnings(r.m) != TF_OK) {
        st = nomem(d, 0);
        goto cleanup;
    }
    *out = r.m;
    r.m = NULL;

cleanup:
    if (parser_ok)
        csv_free(&p);
    row_clear(&w);
    free(w.f);
    reader_clear(&r);
    return st;
}

tf_status tf_case_read(FILE *fp, tf_model **out, tf_diag *d)
{
    source src;
    if (!fp) {
        if (out)
            *out = NULL;
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_case_read: no stream");
    }
    memset(&src, 0, sizeof src);
    src.fp = fp;
    return read_source(&src, "<stream>", out, d);
}

tf_status tf_case_read_string(const char *text, tf_model **out, tf_diag *d)
{
    source src;
    if (!text) {
        if (out)
            *out = NULL;
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_case_read_string: no text");
    }
    memset(&src, 0, sizeof src);
    src.text = text;
    src.len = strlen(text);
    return read_source(&src, "<string>", out, d);
}

tf_status tf_case_read_path(const char *path, tf_model **out, tf_diag *d)
{
    source src;
    tf_status st;

    if (out)
        *out = NULL;
    if (!path)
        return tf_diag_set(d, TF_ERR_INTERNAL, 0, "tf_case_read_path: no path");
    memset(&src, 0, sizeof src);
    if (strcmp(path, "-") == 0) {
        src.fp = stdin;
        return read_source(&src, "<stdin>", out, d);
    }
    src.fp = fopen(path, "r");
    if (!src.fp)
        return tf_diag_set(d, TF_ERR_USAGE, 0, "cannot open '%s': %s", path, strerror(errno));
    st = read_source(&src, path, out, d);
    fclose(src.fp);
    return st;
}
