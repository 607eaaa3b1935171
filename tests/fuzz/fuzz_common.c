/* The scratch file of a fuzz harness: $TMPDIR (or /tmp)/wg-fuzz-<pid><ext>, removed at exit. */
#include "fuzz_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static char scratch[4096];

static void remove_scratch(void) {
  if (scratch[0] != '\0') unlink(scratch);
}

const char *wg_fuzz_file(const uint8_t *data, size_t size, const char *ext) {
  if (scratch[0] == '\0') {
    const char *dir = getenv("TMPDIR");
    if (dir == NULL || dir[0] == '\0') dir = "/tmp";
    int n = snprintf(scratch, sizeof scratch, "%s/wg-fuzz-%ld%s", dir, (long)getpid(), ext);
    if (n < 0 || (size_t)n >= sizeof scratch) abort();
    atexit(remove_scratch);
  }
  FILE *f = fopen(scratch, "wb");
  if (f == NULL) abort();
  if (size > 0 && fwrite(data, 1, size, f) != size) abort();
  if (fclose(f) != 0) abort();
  return scratch;
}
