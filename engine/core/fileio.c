/* Whole-file writes through a temporary file and a rename (wagner/fileio.h). */
#include "wagner/fileio.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* writes all of data to fd, retrying short writes and EINTR */
static int write_all(int fd, const char *data, size_t len) {
  while (len > 0) {
    ssize_t w = write(fd, data, len);
    if (w < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    data += w;
    len -= (size_t)w;
  }
  return 0;
}

static wg_status fail(wg_err *err, const char *path, const char *what, int e) {
  return wg_err_set(err, WG_EIO, "cannot write '%.200s': %s failed (%s)", path, what, strerror(e));
}

/* in place, for targets that are not regular files */
static wg_status write_in_place(const char *path, const char *data, size_t len, wg_err *err) {
  int fd = open(path, O_WRONLY | O_TRUNC);
  if (fd < 0) return wg_err_set(err, WG_EIO, "cannot open '%.200s' for writing: %s", path, strerror(errno));
  if (write_all(fd, data, len) != 0) {
    int e = errno;
    close(fd);
    return fail(err, path, "write", e);
  }
  if (close(fd) != 0) return fail(err, path, "close", errno);
  return WG_OK;
}

wg_status wg_file_write(const char *path, const void *data, size_t len, wg_err *err) {
  if (path == NULL || path[0] == '\0') return wg_err_set(err, WG_EARG, "empty file name");
  struct stat st;
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) return write_in_place(path, data, len, err);
  /* the temporary file: path + ".XXXXXX" in the same folder, so the rename cannot cross
   * file systems */
  size_t n = strlen(path);
  char *tmp = malloc(n + 8);
  if (tmp == NULL) return wg_err_set(err, WG_ENOMEM, "no memory for a file name");
  memcpy(tmp, path, n);
  memcpy(tmp + n, ".XXXXXX", 8);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    int e = errno;
    free(tmp);
    return wg_err_set(err, WG_EIO, "cannot open '%.200s' for writing: %s (a temporary file beside it "
                      "could not be made)", path, strerror(e));
  }
  const char *what = NULL;
  int e = 0;
  if (write_all(fd, data, len) != 0) what = "write", e = errno;
  else if (fsync(fd) != 0 && errno != EINVAL && errno != EROFS) what = "fsync", e = errno;
  /* mkstemp makes the file 0600: give it the mode a plain fopen would (0666 less the umask), or
   * the old file's mode when it replaces one */
  if (what == NULL) {
    mode_t mode;
    if (stat(path, &st) == 0) {
      mode = st.st_mode & 07777;
    } else {
      mode_t um = umask(0);
      umask(um);
      mode = 0666 & ~um;
    }
    (void)fchmod(fd, mode);
  }
  if (close(fd) != 0 && what == NULL) what = "close", e = errno;
  if (what == NULL && rename(tmp, path) != 0) what = "rename", e = errno;
  if (what != NULL) {
    unlink(tmp);
    free(tmp);
    return fail(err, path, what, e);
  }
  free(tmp);
  return WG_OK;
}
