/* Nastran OUTPUT4 ASCII reader and writer. See wagner/op4.h for the format as implemented. */
#include "wagner/op4.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* {====================================================================== line reader */

typedef struct rd {
  FILE *f;
  const char *path;
  char *line;
  size_t cap;
  size_t len; /* without the newline and trailing blanks */
  long lineno;
  int pushed; /* the current line was given back */
  size_t max_numel; /* the per-matrix limit */
} rd;

/* Next non-blank line (1) or end of file (0); -1 on a read error. */
static int rd_next(rd *r) {
  if (r->pushed) {
    r->pushed = 0;
    return 1;
  }
  for (;;) {
    errno = 0;
    ssize_t got = getline(&r->line, &r->cap, r->f);
    if (got < 0) return (ferror(r->f) || errno == ENOMEM) ? -1 : 0;
    r->lineno++;
    size_t n = (size_t)got;
    while (n > 0 && (r->line[n - 1] == '\n' || r->line[n - 1] == '\r' || r->line[n - 1] == ' ' ||
                     r->line[n - 1] == '\t'))
      n--;
    r->line[n] = '\0';
    for (size_t i = 0; i < n; i++)
      if (r->line[i] == '\t') r->line[i] = ' ';
    r->len = n;
    if (n > 0) return 1;
  }
}

static void rd_unread(rd *r) { r->pushed = 1; }

/* A short, printable excerpt of the current line for messages. */
static const char *excerpt(const rd *r, char *buf, size_t len) {
  size_t n = r->len < len - 4 ? r->len : len - 4;
  size_t i = 0;
  for (; i < n; i++) buf[i] = isprint((unsigned char)r->line[i]) ? r->line[i] : '?';
  if (r->len > n) {
    buf[i++] = '.';
    buf[i++] = '.';
    buf[i++] = '.';
  }
  buf[i] = '\0';
  return buf;
}

/* }====================================================================== */

/* {====================================================================== number parsing */

/* One Fortran real in s[0..n): [sign] digits '.' digits [exponent], exponent being a letter
 * E/D/Q (either case) with an optional sign and digits, or a sign and digits without a letter
 * (Fortran's form for three-digit exponents). The decimal point is required: it is what tells a
 * number from an integer record. Blanks around the number are allowed, not inside. */
static int parse_freal(const char *s, size_t n, double *out) {
  size_t a = 0, b = n;
  while (a < b && s[a] == ' ') a++;
  while (b > a && s[b - 1] == ' ') b--;
  if (b - a == 0 || b - a > 60) return 0;
  char buf[72];
  size_t o = 0, i = a;
  if (s[i] == '+' || s[i] == '-') buf[o++] = s[i++];
  int digits = 0, dot = 0;
  for (; i < b; i++) {
    if (isdigit((unsigned char)s[i])) {
      digits++;
      buf[o++] = s[i];
    } else if (s[i] == '.' && !dot) {
      dot = 1;
      buf[o++] = s[i];
    } else {
      break;
    }
  }
  if (!digits || !dot) return 0;
  if (i < b) {
    char c = s[i];
    if (c == 'E' || c == 'e' || c == 'D' || c == 'd' || c == 'Q' || c == 'q')
      i++;
    else if (c != '+' && c != '-')
      return 0;
    buf[o++] = 'e';
    if (i < b && (s[i] == '+' || s[i] == '-')) buf[o++] = s[i++];
    int ed = 0;
    for (; i < b && isdigit((unsigned char)s[i]); i++, ed++) buf[o++] = s[i];
    if (!ed || i != b) return 0;
  }
  buf[o] = '\0';
  char *end;
  errno = 0;
  double v = strtod(buf, &end);
  if (*end != '\0' || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

/* Scans Fortran reals from a line whose fields are not at the expected width: a number ends
 * after its exponent digits (or at a blank); the next one may start right there with its sign. */
static int scan_freals(const char *s, size_t n, double **vals, size_t *cnt, size_t *cap) {
  size_t i = 0;
  for (;;) {
    while (i < n && s[i] == ' ') i++;
    if (i >= n) return 1;
    size_t st = i;
    if (s[i] == '+' || s[i] == '-') i++;
    while (i < n && (isdigit((unsigned char)s[i]) || s[i] == '.')) i++;
    if (i < n && strchr("EeDdQq", s[i]) != NULL) i++;
    if (i < n && (s[i] == '+' || s[i] == '-')) i++;
    while (i < n && isdigit((unsigned char)s[i])) i++;
    double v;
    if (!parse_freal(s + st, i - st, &v)) return 0;
    if (*cnt == *cap) {
      size_t nc = *cap ? 2 * *cap : 64;
      double *p = realloc(*vals, nc * sizeof *p);
      if (p == NULL) return -1;
      *vals = p;
      *cap = nc;
    }
    (*vals)[(*cnt)++] = v;
  }
}

/* The numbers of a line: fields of `width` characters when they fit, else the scanner.
 * Appends to vals; 1 on success, 0 if the line is not a line of numbers, -1 out of memory. */
static int parse_values(const char *s, size_t n, int width, double **vals, size_t *cnt,
                        size_t *cap) {
  if (memchr(s, '.', n) == NULL) return 0;
  size_t save = *cnt;
  if (width > 0) {
    size_t nf = (n + (size_t)width - 1) / (size_t)width;
    int ok = 1;
    for (size_t f = 0; f < nf && ok; f++) {
      size_t a = f * (size_t)width, b = a + (size_t)width < n ? a + (size_t)width : n;
      double v;
      if (!parse_freal(s + a, b - a, &v)) {
        ok = 0;
        break;
      }
      if (*cnt == *cap) {
        size_t nc = *cap ? 2 * *cap : 64;
        double *p = realloc(*vals, nc * sizeof *p);
        if (p == NULL) return -1;
        *vals = p;
        *cap = nc;
      }
      (*vals)[(*cnt)++] = v;
    }
    if (ok) return 1;
    *cnt = save;
  }
  int r = scan_freals(s, n, vals, cnt, cap);
  if (r != 1) *cnt = save;
  return r;
}

/* An integer token [sign]digits in s[0..n) (blanks around allowed). */
static int parse_int(const char *s, size_t n, long long *v) {
  size_t a = 0, b = n;
  while (a < b && s[a] == ' ') a++;
  while (b > a && s[b - 1] == ' ') b--;
  if (a == b || b - a > 18) return 0;
  size_t i = a;
  if (s[i] == '+' || s[i] == '-') i++;
  if (i == b) return 0;
  for (size_t j = i; j < b; j++)
    if (!isdigit((unsigned char)s[j])) return 0;
  char buf[24];
  memcpy(buf, s + a, b - a);
  buf[b - a] = '\0';
  *v = strtoll(buf, NULL, 10);
  return 1;
}

/* An integer record of up to maxn integers: blank-separated tokens, or (when fields of 8 ran
 * together) fixed fields of 8. Returns the count, or -1 if the line is not an integer record. */
static int parse_ints(const char *s, size_t n, long long *v, int maxn) {
  if (memchr(s, '.', n) != NULL) return -1;
  int cnt = 0, ok = 1;
  size_t i = 0;
  while (ok) {
    while (i < n && s[i] == ' ') i++;
    if (i >= n) break;
    size_t st = i;
    while (i < n && s[i] != ' ') i++;
    if (cnt == maxn || !parse_int(s + st, i - st, &v[cnt]))
      ok = 0;
    else
      cnt++;
  }
  if (ok) return cnt;
  size_t nf = (n + 7) / 8;
  if (nf > (size_t)maxn) return -1;
  for (size_t f = 0; f < nf; f++) {
    size_t a = 8 * f, b = a + 8 < n ? a + 8 : n;
    if (!parse_int(s + a, b - a, &v[f])) return -1;
  }
  return (int)nf;
}

/* The field width of a Fortran format such as "1P,3E23.16" or "5E16.9" (0 if none found). */
static int format_width(const char *fmt) {
  int w = 0;
  for (const char *p = fmt; *p; p++) {
    if (strchr("EeDd", *p) != NULL && isdigit((unsigned char)p[1])) {
      char *end;
      long v = strtol(p + 1, &end, 10);
      if (*end == '.' && v > 0 && v < 100) w = (int)v;
    }
  }
  return w;
}

/* }====================================================================== */

/* {====================================================================== reader */

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static wg_status
rd_err(rd *r, wg_err *err, const char *fmt, ...) {
  char msg[WG_ERR_MSGLEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return wg_err_set(err, WG_EARG, "%s:%ld: %s", r->path, r->lineno, msg);
}

void wg_op4_free(wg_op4 *f) {
  if (f == NULL) return;
  for (int i = 0; i < f->count; i++) wg_mat_free(f->e[i].A);
  free(f->e);
  free(f);
}

/* A line that starts like a matrix header: four integers (fixed fields of 8, or blank
 * separated) followed by more text. */
static int looks_like_header(const char *s, size_t n) {
  long long v;
  int ok = n > 32;
  for (int i = 0; ok && i < 4; i++) ok = parse_int(s + 8 * i, 8, &v);
  if (ok) return 1;
  size_t i = 0;
  for (int t = 0; t < 4; t++) {
    while (i < n && s[i] == ' ') i++;
    size_t st = i;
    while (i < n && s[i] != ' ') i++;
    if (st == i || !parse_int(s + st, i - st, &v)) return 0;
  }
  while (i < n && s[i] == ' ') i++;
  return i < n;
}

/* Reads numbers up to the next line that is not a line of numbers (given back). Returns 1, or
 * 2 when that line has a decimal point but is neither numbers nor a matrix header (a number
 * that does not parse), or -1 (out of memory, read error). */
static int read_numbers(rd *r, int width, double **vals, size_t *cnt, size_t *cap) {
  *cnt = 0;
  for (;;) {
    int g = rd_next(r);
    if (g < 0) return -1;
    if (g == 0) return 1;
    int p = parse_values(r->line, r->len, width, vals, cnt, cap);
    if (p < 0) return -1;
    if (p == 0) {
      if (memchr(r->line, '.', r->len) != NULL && !looks_like_header(r->line, r->len)) return 2;
      rd_unread(r);
      return 1;
    }
  }
}

/* Reports a line of numbers that cannot be read (read_numbers returned 2). */
static wg_status bad_numbers(rd *r, const wg_op4_entry *e, const char *fmt, wg_err *err) {
  char ex[48];
  return rd_err(r, err, "cannot read numbers of matrix %s in format %s: '%s'", e->name,
                fmt[0] ? fmt : "(none given)", excerpt(r, ex, sizeof ex));
}

typedef struct mat_ctx {
  wg_op4_entry *e;
  int wpn, npt, width;
  const char *fmt;
} mat_ctx;

/* Stores cnt numbers as entries of column icol (1-based) from row row0 (1-based). */
static wg_status store(rd *r, const mat_ctx *c, long long icol, long long row0, const double *v,
                       size_t cnt, const char *where, wg_err *err) {
  wg_op4_entry *e = c->e;
  if (cnt % (size_t)c->npt != 0)
    return rd_err(r, err, "%s of %s: %zu numbers cannot be complex (real, imaginary) pairs", where,
                  e->name, cnt);
  size_t nt = cnt / (size_t)c->npt;
  if (row0 < 1 || (long long)nt > (long long)e->nrow - (row0 - 1))
    return rd_err(r, err, "%s of %s: %zu entries from row %lld do not fit in its %d rows", where,
                  e->name, nt, row0, e->nrow);
  for (size_t t = 0; t < nt; t++) {
    size_t i = (size_t)(row0 - 1) + t, j = (size_t)(icol - 1);
    if (e->A->kind == WG_REAL)
      WG_AT(e->A, i, j) = v[t];
    else
      WG_CAT(e->A, i, j) = CMPLX(v[2 * t], v[2 * t + 1]);
  }
  return WG_OK;
}

/* The count of numbers read matches `words` in Nastran words (or, leniently, in numbers). */
static int count_matches(const mat_ctx *c, size_t cnt, long long words) {
  return (long long)cnt * c->wpn == words || (long long)cnt == words;
}

static wg_status read_matrix(rd *r, wg_op4_entry *e, int width, const char *fmt, double **vals,
                             size_t *cap, wg_err *err) {
  mat_ctx c = {e, (e->type == 1 || e->type == 3) ? 1 : 2, e->type >= 3 ? 2 : 1, width, fmt};
  char ex[48], where[64];
  long long v[4];
  size_t cnt = 0;
  for (;;) {
    int g = rd_next(r);
    if (g < 0) return wg_err_set(err, WG_EARG, "%s: read error", r->path);
    if (g == 0)
      return rd_err(r, err,
                    "end of file inside matrix %s (header at line %d): expected a column record "
                    "or the end record (column %d)",
                    e->name, e->line, e->ncol + 1);
    int ni = parse_ints(r->line, r->len, v, 3);
    if (ni != 3) {
      if (memchr(r->line, '.', r->len) != NULL && !looks_like_header(r->line, r->len))
        return bad_numbers(r, e, fmt, err);
      return rd_err(r, err,
                    "expected a column record of matrix %s (3 integers: column, first row, "
                    "number of words), got '%s'",
                    e->name, excerpt(r, ex, sizeof ex));
    }
    long long icol = v[0], irow = v[1], nw = v[2];
    if (icol > e->ncol) { /* the end record and its number(s) */
      int rn = read_numbers(r, width, vals, &cnt, cap);
      if (rn < 0) return wg_err_set(err, WG_ENOMEM, "%s: out of memory or read error", r->path);
      if (rn == 2) return bad_numbers(r, e, fmt, err);
      return WG_OK;
    }
    if (icol < 1)
      return rd_err(r, err, "column record of matrix %s has column %lld (expected 1 to %d)",
                    e->name, icol, e->ncol + 1);
    if (nw < 0 || irow < 0)
      return rd_err(r, err, "column record of matrix %s has first row %lld and %lld words", e->name,
                    irow, nw);
    snprintf(where, sizeof where, "column %lld", icol);
    if (irow > 0) { /* dense column */
      long line0 = r->lineno;
      int rn = read_numbers(r, width, vals, &cnt, cap);
      if (rn < 0) return wg_err_set(err, WG_ENOMEM, "%s: out of memory or read error", r->path);
      if (rn == 2) return bad_numbers(r, e, fmt, err);
      if (!count_matches(&c, cnt, nw)) {
        long keep = r->lineno;
        r->lineno = line0;
        wg_status st = rd_err(r, err,
                              "%s of %s announces %lld words (%lld %s number%s) but %zu numbers "
                              "follow",
                              where, e->name, nw, nw / c.wpn,
                              c.wpn == 2 ? "double-precision" : "single-precision",
                              nw / c.wpn == 1 ? "" : "s", cnt);
        r->lineno = keep;
        return st;
      }
      wg_status st = store(r, &c, icol, irow, *vals, cnt, where, err);
      if (st != WG_OK) return st;
      continue;
    }
    /* sparse column: strings until the next column record */
    for (;;) {
      g = rd_next(r);
      if (g < 0) return wg_err_set(err, WG_EARG, "%s: read error", r->path);
      if (g == 0) break; /* reported as a missing end record by the loop above */
      ni = parse_ints(r->line, r->len, v, 3);
      if (ni == 3) {
        rd_unread(r);
        break;
      }
      long long row, words;
      if (ni == 1) {
        long long is = v[0], L = is / 65536 - 1;
        row = is - 65536 * (L + 1);
        words = L;
      } else if (ni == 2) {
        words = v[0] - 1;
        row = v[1];
      } else {
        return rd_err(r, err,
                      "expected a string header in sparse %s of %s (IROW + 65536 (L + 1), or "
                      "L + 1 and IROW for BIGMAT), got '%s'",
                      where, e->name, excerpt(r, ex, sizeof ex));
      }
      if (row < 1 || words < 0)
        return rd_err(r, err, "string header in %s of %s gives row %lld and %lld words", where,
                      e->name, row, words);
      long line0 = r->lineno;
      int rn = read_numbers(r, width, vals, &cnt, cap);
      if (rn < 0) return wg_err_set(err, WG_ENOMEM, "%s: out of memory or read error", r->path);
      if (rn == 2) return bad_numbers(r, e, fmt, err);
      if ((long long)cnt * c.wpn != words) { /* strings: Nastran's word count only */
        r->lineno = line0;
        return rd_err(r, err,
                      "string at row %lld of %s of %s announces %lld words (%lld %s number%s) "
                      "but %zu numbers follow",
                      row, where, e->name, words, words / c.wpn,
                      c.wpn == 2 ? "double-precision" : "single-precision",
                      words / c.wpn == 1 ? "" : "s", cnt);
      }
      wg_status st = store(r, &c, icol, row, *vals, cnt, where, err);
      if (st != WG_OK) return st;
    }
  }
}

/* Parses a header record into e; fmt receives the format text (e.g. "1P,3E23.16"). */
static wg_status read_header(rd *r, wg_op4_entry *e, char *fmt, size_t fmtlen, wg_err *err) {
  long long v[4];
  const char *s = r->line;
  size_t na = 0, nb = 0, fa = 0, fb = 0;
  int ok = r->len > 32;
  for (int i = 0; ok && i < 4; i++) ok = parse_int(s + 8 * i, 8, &v[i]);
  if (ok) { /* FORMAT(4I8, A8, A) */
    na = 32;
    nb = r->len < 40 ? r->len : 40;
    fa = nb;
    fb = r->len;
  } else { /* blank-separated fallback: 4 integers, the name, the format */
    size_t ts[6], te[6];
    int nt = 0;
    for (size_t i = 0; i < r->len && nt < 6;) {
      while (i < r->len && s[i] == ' ') i++;
      if (i >= r->len) break;
      ts[nt] = i;
      while (i < r->len && s[i] != ' ') i++;
      te[nt++] = i;
    }
    ok = nt >= 5;
    for (int i = 0; ok && i < 4; i++) ok = parse_int(s + ts[i], te[i] - ts[i], &v[i]);
    if (ok) {
      na = ts[4];
      nb = te[4];
      fa = nt > 5 ? ts[5] : r->len;
      fb = r->len;
    }
  }
  char ex[48];
  if (!ok)
    return rd_err(r, err,
                  "expected a matrix header (NCOL, NROW, FORM, TYPE as 4I8, then the name), "
                  "got '%s'",
                  excerpt(r, ex, sizeof ex));
  while (na < nb && s[na] == ' ') na++;
  while (nb > na && s[nb - 1] == ' ') nb--;
  while (fa < fb && s[fa] == ' ') fa++;
  if (nb == na)
    return rd_err(r, err, "the matrix header has no name: '%s'", excerpt(r, ex, sizeof ex));
  if (nb - na > 8)
    return rd_err(r, err, "matrix name '%.*s' is longer than 8 characters", (int)(nb - na), s + na);
  memcpy(e->name, s + na, nb - na);
  e->name[nb - na] = '\0';
  snprintf(fmt, fmtlen, "%.*s", (int)(fb - fa), s + fa);
  long long ncol = v[0], nrow = v[1];
  e->form = (int)v[2];
  e->type = (int)v[3];
  e->line = (int)r->lineno;
  if (v[3] < 1 || v[3] > 4)
    return rd_err(r, err,
                  "matrix %s has type %lld (expected 1 real single, 2 real double, 3 complex "
                  "single or 4 complex double)",
                  e->name, v[3]);
  if (ncol < 0 || nrow == 0 || ncol > WG_MAT_MAXDIM || nrow > WG_MAT_MAXDIM ||
      -nrow > WG_MAT_MAXDIM)
    return rd_err(r, err, "matrix %s has %lld columns and %lld rows", e->name, ncol, nrow);
  e->bigmat = nrow < 0;
  e->nrow = (int)(nrow < 0 ? -nrow : nrow);
  e->ncol = (int)ncol;
  if ((size_t)e->nrow * (size_t)e->ncol > r->max_numel)
    return rd_err(r, err, "matrix %s is %dx%d, larger than the reader's limit of %zu elements "
                  "(wagner.io.op4.max_elements)", e->name, e->nrow, e->ncol, r->max_numel);
  return WG_OK;
}

static int looks_binary(FILE *f) {
  unsigned char b[4];
  size_t got = fread(b, 1, 4, f);
  rewind(f);
  if (got < 4) return 0;
  uint32_t le = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
  uint32_t be = (uint32_t)b[3] | (uint32_t)b[2] << 8 | (uint32_t)b[1] << 16 | (uint32_t)b[0] << 24;
  return le == 24 || be == 24;
}

wg_op4 *wg_op4_read(const char *path, wg_err *err) { return wg_op4_read_max(path, 0, err); }

wg_op4 *wg_op4_read_max(const char *path, size_t max_numel, wg_err *err) {
  FILE *f = fopen(path, "rb");
  if (f == NULL) {
    wg_err_set(err, WG_EARG, "cannot open '%s' (%s)", path, strerror(errno));
    return NULL;
  }
  if (looks_binary(f)) {
    fclose(f);
    wg_err_set(err, WG_EUNSUPPORTED,
               "'%s' is a binary OUTPUT4 file; only the ASCII (formatted) variant is read "
               "(write it with OUTPUT4 ... FORMATTED, or ITAPE < 0)",
               path);
    return NULL;
  }
  rd r = {f, path, NULL, 0, 0, 0, 0, max_numel > 0 ? max_numel : WG_OP4_MAXNUMEL};
  wg_op4 *out = calloc(1, sizeof *out);
  double *vals = NULL;
  size_t vcap = 0;
  int cap = 0;
  wg_status st = WG_OK;
  if (out == NULL) st = wg_err_set(err, WG_ENOMEM, "out of memory reading '%s'", path);
  while (st == WG_OK) {
    int g = rd_next(&r);
    if (g < 0) {
      st = wg_err_set(err, WG_EARG, "%s: read error (%s)", path, strerror(errno));
      break;
    }
    if (g == 0) break;
    if (out->count == cap) {
      int nc = cap ? 2 * cap : 8;
      wg_op4_entry *p = realloc(out->e, (size_t)nc * sizeof *p);
      if (p == NULL) {
        st = wg_err_set(err, WG_ENOMEM, "out of memory reading '%s'", path);
        break;
      }
      out->e = p;
      cap = nc;
    }
    wg_op4_entry *e = &out->e[out->count];
    memset(e, 0, sizeof *e);
    char fmt[64] = "";
    if ((st = read_header(&r, e, fmt, sizeof fmt, err)) != WG_OK) break;
    e->A = wg_mat_new(e->nrow, e->ncol, e->type >= 3 ? WG_COMPLEX : WG_REAL, err);
    if (e->A == NULL) {
      st = err ? err->status : WG_ENOMEM;
      break;
    }
    out->count++;
    st = read_matrix(&r, e, format_width(fmt), fmt, &vals, &vcap, err);
  }
  if (st == WG_OK && out->count == 0)
    st = wg_err_set(err, WG_EARG, "%s: no matrix found (the file is empty)", path);
  free(vals);
  free(r.line);
  fclose(f);
  if (st != WG_OK) {
    wg_op4_free(out);
    return NULL;
  }
  return out;
}

/* }====================================================================== */

/* {====================================================================== writer */

/* x in Fortran 1P,Ew.d style (d digits after the point), right-aligned in width characters;
 * a three-digit exponent is written without its letter, as Fortran does. */
static void fortran_e(char *out, double x, int digits, int width, char expch) {
  char buf[48];
  snprintf(buf, sizeof buf, "%.*E", digits, x);
  char *e = strchr(buf, 'E');
  char tmp[64];
  if (e != NULL) {
    size_t ndig = strlen(e + 2);
    *e = '\0';
    if (ndig >= 3)
      snprintf(tmp, sizeof tmp, "%s%s", buf, e + 1);
    else
      snprintf(tmp, sizeof tmp, "%s%c%s", buf, expch, e + 1);
  } else {
    snprintf(tmp, sizeof tmp, "%s", buf);
  }
  snprintf(out, (size_t)width + 1, "%*s", width, tmp);
}

typedef struct wr {
  FILE *f;
  int per_line, digits, width;
  char expch;
  int on_line; /* numbers on the current line */
} wr;

static void wr_num(wr *w, double x) {
  char buf[64];
  fortran_e(buf, x, w->digits, w->width, w->expch);
  fputs(buf, w->f);
  if (++w->on_line == w->per_line) {
    fputc('\n', w->f);
    w->on_line = 0;
  }
}

static void wr_end_numbers(wr *w) {
  if (w->on_line > 0) fputc('\n', w->f);
  w->on_line = 0;
}

static int nonzero(const wg_mat *A, int i, int j) {
  if (A->kind == WG_REAL) return WG_AT(A, i, j) != 0.0;
  double complex z = WG_CAT(A, i, j);
  return creal(z) != 0.0 || cimag(z) != 0.0;
}

static void wr_entry(wr *w, const wg_mat *A, int i, int j) {
  if (A->kind == WG_REAL) {
    wr_num(w, WG_AT(A, i, j));
  } else {
    wr_num(w, creal(WG_CAT(A, i, j)));
    wr_num(w, cimag(WG_CAT(A, i, j)));
  }
}

static int exactly_symmetric(const wg_mat *A) {
  if (A->m != A->n) return 0;
  for (int j = 0; j < A->n; j++)
    for (int i = j + 1; i < A->n; i++)
      if (wg_mat_getz(A, (size_t)j * A->m + i) != wg_mat_getz(A, (size_t)i * A->m + j)) return 0;
  return 1;
}

wg_status wg_op4_write(const char *path, int count, const char *const names[],
                       const wg_mat *const mats[], const wg_op4_wopts *opts, wg_err *err) {
  wg_op4_wopts o = {WG_OP4_DENSE, 0, 'E'};
  if (opts != NULL) o = *opts;
  if (o.exponent != 'E' && o.exponent != 'D')
    return wg_err_set(err, WG_EARG, "exponent letter must be 'E' or 'D', got '%c'", o.exponent);
  if (count < 1) return wg_err_set(err, WG_EARG, "no matrix to write");
  for (int m = 0; m < count; m++) {
    const char *nm = names[m];
    const wg_mat *A = mats[m];
    size_t len = nm ? strlen(nm) : 0;
    if (len < 1 || len > 8)
      return wg_err_set(err, WG_EARG, "matrix name '%s' must have 1 to 8 characters", nm ? nm : "");
    for (size_t i = 0; i < len; i++)
      if (!isgraph((unsigned char)nm[i]))
        return wg_err_set(err, WG_EARG, "matrix name '%s' has a blank or unprintable character",
                          nm);
    if (A->m < 1)
      return wg_err_set(err, WG_EDIM, "matrix %s has no rows (%dx%d): OUTPUT4 cannot hold it", nm,
                        A->m, A->n);
    if (o.storage == WG_OP4_STRINGS && A->m >= 65536)
      return wg_err_set(err, WG_EDIM,
                        "matrix %s has %d rows: sparse strings need fewer than 65536 (use BIGMAT)",
                        nm, A->m);
    size_t N = wg_mat_numel(A);
    for (size_t p = 0; p < N; p++) {
      double complex z = wg_mat_getz(A, p);
      if (!isfinite(creal(z)) || !isfinite(cimag(z)))
        return wg_err_set(err, WG_ENONFINITE, "matrix %s has a NaN or Inf at (%d,%d)", nm,
                          (int)(p % (size_t)A->m) + 1, (int)(p / (size_t)A->m) + 1);
    }
  }
  FILE *f = fopen(path, "w");
  if (f == NULL)
    return wg_err_set(err, WG_EARG, "cannot open '%s' for writing (%s)", path, strerror(errno));
  wr w = {f, o.single ? 5 : 3, o.single ? 9 : 16, o.single ? 16 : 23, o.exponent, 0};
  int wpn = o.single ? 1 : 2;
  for (int m = 0; m < count; m++) {
    const wg_mat *A = mats[m];
    int cx = A->kind == WG_COMPLEX, npt = cx ? 2 : 1;
    int type = o.single ? (cx ? 3 : 1) : (cx ? 4 : 2);
    int form = exactly_symmetric(A) ? 6 : (A->m == A->n ? 1 : 2);
    fprintf(f, "%8d%8d%8d%8d%-8s1P,%d%c%d.%d\n", A->n, o.storage == WG_OP4_BIGMAT ? -A->m : A->m,
            form, type, names[m], w.per_line, o.exponent, w.width, w.digits);
    for (int j = 0; j < A->n; j++) {
      int i0 = -1, i1 = -1;
      for (int i = 0; i < A->m; i++)
        if (nonzero(A, i, j)) {
          if (i0 < 0) i0 = i;
          i1 = i;
        }
      if (i0 < 0) continue;
      if (o.storage == WG_OP4_DENSE) {
        fprintf(f, "%8d%8d%8d\n", j + 1, i0 + 1, (i1 - i0 + 1) * npt * wpn);
        for (int i = i0; i <= i1; i++) wr_entry(&w, A, i, j);
        wr_end_numbers(&w);
        continue;
      }
      int hdr = o.storage == WG_OP4_BIGMAT ? 2 : 1;
      long long nw = 0;
      for (int i = i0; i <= i1;) {
        if (!nonzero(A, i, j)) {
          i++;
          continue;
        }
        int s = i;
        while (i <= i1 && nonzero(A, i, j)) i++;
        nw += hdr + (long long)(i - s) * npt * wpn;
      }
      fprintf(f, "%8d%8d%8lld\n", j + 1, 0, nw);
      for (int i = i0; i <= i1;) {
        if (!nonzero(A, i, j)) {
          i++;
          continue;
        }
        int s = i;
        while (i <= i1 && nonzero(A, i, j)) i++;
        long long L = (long long)(i - s) * npt * wpn;
        if (o.storage == WG_OP4_BIGMAT)
          fprintf(f, "%8lld%8d\n", L + 1, s + 1);
        else
          fprintf(f, "%8lld\n", (long long)(s + 1) + 65536LL * (L + 1));
        for (int r = s; r < i; r++) wr_entry(&w, A, r, j);
        wr_end_numbers(&w);
      }
    }
    fprintf(f, "%8d%8d%8d\n", A->n + 1, 1, 1);
    wr_num(&w, 1.0);
    wr_end_numbers(&w);
  }
  int bad = ferror(f);
  if (fclose(f) != 0) bad = 1;
  if (bad) return wg_err_set(err, WG_EARG, "error writing '%s' (%s)", path, strerror(errno));
  return WG_OK;
}

/* }====================================================================== */
