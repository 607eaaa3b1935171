/* Shared by the Wagner fuzz harnesses: the input bytes go to a scratch file (the readers take
 * paths), one per process, written again for every input. */
#ifndef WG_FUZZ_COMMON_H
#define WG_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

/* Writes data to this process's scratch file, whose name ends in ext (".op4", ".lua", ...),
 * and returns its path (static storage; the same path on every call). Aborts if the file
 * cannot be written: a harness that cannot write its input is broken, not the reader. */
const char *wg_fuzz_file(const uint8_t *data, size_t size, const char *ext);

#endif
