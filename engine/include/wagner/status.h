/* Wagner status codes and error records.
 *
 * The C core never exits, never longjmps and keeps no global error state: every fallible
 * function returns a wg_status and, when given one, writes a human-readable account of the
 * failure (with the numbers involved) into a caller-owned wg_err record. The Lua binding turns
 * that record into an error message naming the Lua function and argument.
 */
#ifndef WAGNER_STATUS_H
#define WAGNER_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The list of codes, with their generic messages (an X-macro, as SUNDIALS does). */
#define WG_STATUS_LIST(X)                                                      \
  X(WG_OK, "success")                                                          \
  X(WG_EARG, "invalid argument")                                               \
  X(WG_EDIM, "dimension mismatch")                                             \
  X(WG_ENOTSQUARE, "matrix is not square")                                     \
  X(WG_ENOMEM, "out of memory")                                                \
  X(WG_ESINGULAR, "matrix is singular")                                        \
  X(WG_ENOTPD, "matrix is not positive definite")                              \
  X(WG_ENONFINITE, "value is NaN or infinite")                                 \
  X(WG_ERANGE, "index out of range")                                           \
  X(WG_ELAPACK, "LAPACK reported an error")                                    \
  X(WG_ENOCONV, "iteration did not converge")                                  \
  X(WG_ECALLBACK, "a callback failed")                                         \
  X(WG_EINTR, "interrupted")                                                   \
  X(WG_EUNSUPPORTED, "operation not supported")                                \
  X(WG_EIO, "input/output error")

typedef enum wg_status {
#define WG_X_ENUM(code, msg) code,
  WG_STATUS_LIST(WG_X_ENUM)
#undef WG_X_ENUM
  WG_STATUS_COUNT
} wg_status;

/* The generic message of a code ("matrix is singular"); never NULL. */
const char *wg_strerror(wg_status s);
/* The code's name ("WG_ESINGULAR"); never NULL. */
const char *wg_status_name(wg_status s);

#define WG_ERR_MSGLEN 320

/* An error record: the status and a specific message. Callers own it (usually on the stack). */
typedef struct wg_err {
  wg_status status;
  char msg[WG_ERR_MSGLEN];
} wg_err;

/* Clears a record (status WG_OK, empty message). err may be NULL. */
void wg_err_clear(wg_err *err);

/* Records status s with a printf-style message and returns s, so a failing function can
 * `return wg_err_set(err, WG_EDIM, "A is %lldx%lld, B is %lldx%lld", ...)`. err may be NULL. */
wg_status wg_err_set(wg_err *err, wg_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ---- interruption -----------------------------------------------------------------------
 * Long C loops poll wg_interrupted() and return WG_EINTR when it is set. A SIGINT handler
 * (the REPL's) calls wg_interrupt_request(), which is async-signal-safe. The flag is the one
 * piece of process-wide state in the core; it carries no error information. */
void wg_interrupt_request(void);
int wg_interrupted(void);
void wg_interrupt_clear(void);

#ifdef __cplusplus
}
#endif
#endif
