/* libFuzzer harness: the CSV matrix reader (engine/io/csv.c) called directly, and the re,im
 * pairing of its result when the column count is even. A refusal with an error is fine; a
 * crash, a leak, a sanitizer report or a hang is a finding. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_common.h"
#include "wagner/csvmat.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = wg_fuzz_file(data, size, ".csv");
  wg_err err;
  wg_err_clear(&err);
  wg_mat *A = wg_csv_read(path, &err);
  if (A == NULL) return 0;
  volatile double sink = 0;
  const double *v = A->data;
  for (size_t i = 0; i < (size_t)A->m * (size_t)A->n; i++) sink += v[i];
  (void)sink;
  if (A->n % 2 == 0) {
    wg_mat *Z = wg_mat_new(A->m, A->n / 2, WG_COMPLEX, NULL);
    if (Z != NULL) {
      wg_csv_pairs(Z, A, &err);
      wg_mat_free(Z);
    }
  }
  wg_mat_free(A);
  return 0;
}
