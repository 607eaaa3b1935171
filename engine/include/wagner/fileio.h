/* Writing whole files so that a write never lies and never leaves a torn file behind.
 *
 * wg_file_write writes the bytes to a new temporary file in the target's folder, checks every
 * write, the flush, fsync and the close, and only then renames it over the target: a reader
 * sees the old file or the new one, never a fragment, and a failure (disk full, a file-size
 * limit, a folder that cannot be written) is reported with the reason and leaves the old file
 * as it was. A target that exists and is not a regular file (a device such as /dev/full or
 * /dev/stdout, a FIFO) is written in place, with the same checks, since it cannot be replaced.
 */
#ifndef WAGNER_FILEIO_H
#define WAGNER_FILEIO_H

#include <stddef.h>

#include "wagner/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writes len bytes of data as the whole content of path. WG_EIO (err: the path, the step that
 * failed and strerror) on failure, WG_EARG for an empty path. */
wg_status wg_file_write(const char *path, const void *data, size_t len, wg_err *err);

#ifdef __cplusplus
}
#endif
#endif
