/* libFuzzer harness: the OUTPUT4 reader (engine/io/op4.c) called directly. Any input may be
 * refused with an error; a crash, a leak, a sanitizer report or a hang is a finding. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_common.h"
#include "wagner/op4.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = wg_fuzz_file(data, size, ".op4");
  wg_err err;
  wg_err_clear(&err);
  wg_op4 *f = wg_op4_read(path, &err);
  if (f == NULL) return 0;
  /* touch every value, so a matrix that claims more than it holds is seen by ASan */
  volatile double sink = 0;
  for (int k = 0; k < f->count; k++) {
    const wg_op4_entry *e = &f->e[k];
    const wg_mat *A = e->A;
    if (A == NULL) continue;
    size_t n = (size_t)A->m * (size_t)A->n * (A->kind == WG_COMPLEX ? 2u : 1u);
    const double *v = A->data;
    for (size_t i = 0; i < n; i++) sink += v[i];
  }
  (void)sink;
  wg_op4_free(f);
  return 0;
}
