/* Nastran OUTPUT4 (op4) matrix files, ASCII (formatted) variant.
 *
 * A file holds one or more matrices, each
 *
 *   header record   NCOL, NROW, NF (form), NTYPE, NAME (8 characters) and the Fortran format of
 *                   the numbers, e.g. "1P,3E23.16" or "1P,5E16.9" (FORMAT(4I8, A8, A)).
 *                   NROW < 0 marks a BIGMAT (sparse, large) matrix.
 *   column records  ICOL, IROW, NW (3I8), followed by NW words of numbers:
 *                     IROW > 0: dense -- the column's entries from row IROW on;
 *                     IROW = 0: sparse -- strings of consecutive nonzero entries, each
 *                       preceded by a string header: one integer IS = IROW + 65536 (L + 1)
 *                       (L = words in the string), or for a BIGMAT matrix two integers
 *                       L + 1, IROW.
 *   end record      ICOL = NCOL + 1 (usually "NCOL+1 1 1" and the number 1.0).
 *
 * NTYPE: 1 real single, 2 real double, 3 complex single, 4 complex double; a complex entry is
 * written as its real then imaginary part. Words are Nastran's 4-byte words: a double-precision
 * number counts as two. The reader reads every number up to the next integer record and checks
 * the count against the word count: for sparse strings exactly (Nastran's convention), for
 * dense columns also when NW counts numbers instead of words, as some third-party writers do.
 *
 * Numbers are read by field width (from the header's format, e.g. 23 for 3E23.16), so fields
 * that run together ("1.0E+00-2.0E+00") are split correctly; E and D exponents are accepted,
 * and so is Fortran's exponent without a letter for three-digit exponents ("1.0-100"). A line
 * whose fields do not sit at the format's width is split by a scanner of Fortran numbers. All
 * values are read into double precision (real or complex wg_mat, whatever the precision in the
 * file). Forms are informational: every column present in the file is stored as written.
 * Binary OUTPUT4 files are recognised and refused.
 */
#ifndef WAGNER_OP4_H
#define WAGNER_OP4_H

#include "wagner/mat.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wg_op4_entry {
  char name[9];   /* blank-trimmed */
  int nrow, ncol; /* nrow > 0 (the sign of a BIGMAT header is in `bigmat`) */
  int form, type; /* NF, NTYPE as in the file */
  int bigmat;     /* 1 if the header's NROW was negative */
  int line;       /* line of the header record */
  wg_mat *A;      /* nrow x ncol, real (types 1, 2) or complex (3, 4); owned (wg_mat_new) */
} wg_op4_entry;

typedef struct wg_op4 {
  int count;
  wg_op4_entry *e;
} wg_op4;

/* The default largest element count of one matrix (2^24: a 4096 x 4096 complex matrix, 256
 * MiB), a guard against headers that claim more than any model needs: the reader allocates a
 * matrix as its header declares, before its columns are read. wg_op4_read_max takes another. */
#define WG_OP4_MAXNUMEL ((size_t)1 << 24)

/* Reads every matrix of the file; NULL on failure, with err giving "path:line: what was
 * expected". */
wg_op4 *wg_op4_read(const char *path, wg_err *err);
/* The same with a limit of max_numel elements per matrix (0: WG_OP4_MAXNUMEL). */
wg_op4 *wg_op4_read_max(const char *path, size_t max_numel, wg_err *err);
void wg_op4_free(wg_op4 *f);

typedef enum wg_op4_storage {
  WG_OP4_DENSE = 0,   /* IROW > 0 columns, from the first to the last nonzero row */
  WG_OP4_STRINGS = 1, /* sparse strings with IS = IROW + 65536 (L + 1) headers (NROW < 65536) */
  WG_OP4_BIGMAT = 2   /* NROW < 0 in the header, strings with (L + 1, IROW) headers */
} wg_op4_storage;

typedef struct wg_op4_wopts {
  wg_op4_storage storage;
  int single;    /* 1: NTYPE 1 / 3 written as 1P,5E16.9; 0 (default): NTYPE 2 / 4, 1P,3E23.16 */
  char exponent; /* 'E' (default) or 'D' */
} wg_op4_wopts;

/* Writes count matrices to path (replacing it). Names are 1 to 8 printable characters without
 * blanks; every value must be finite. Form is 6 for an exactly symmetric square matrix, 1 for
 * another square one, 2 for a rectangular one. opts may be NULL (dense, double, 'E'). */
wg_status wg_op4_write(const char *path, int count, const char *const names[],
                       const wg_mat *const mats[], const wg_op4_wopts *opts, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
