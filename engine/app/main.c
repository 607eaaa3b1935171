/* The wagner executable: Lua 5.4 with the Wagner engine preloaded. It runs scripts the way
 * the stock `lua` interpreter does (same options, same `arg` table, same exit codes) and,
 * without a script and with a terminal on stdin, starts the REPL of repl.c.
 *
 * Derived from lua.c of Lua 5.4.6 (www.lua.org), under the MIT licence:
 *
 *   Copyright (C) 1994-2023 Lua.org, PUC-Rio.
 *
 *   Permission is hereby granted, free of charge, to any person obtaining a copy of this
 *   software and associated documentation files (the "Software"), to deal in the Software
 *   without restriction, including without limitation the rights to use, copy, modify,
 *   merge, publish, distribute, sublicense, and/or sell copies of the Software, and to
 *   permit persons to whom the Software is furnished to do so, subject to the following
 *   conditions:
 *
 *   The above copyright notice and this permission notice shall be included in all copies
 *   or substantial portions of the Software.
 *
 *   THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED,
 *   INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A
 *   PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT
 *   HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF
 *   CONTRACT, TORT OR OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR
 *   THE USE OR OTHER DEALINGS IN THE SOFTWARE.
 *
 * Changes from lua.c: the program name is always "wagner"; the engine is preloaded
 * (package.preload["wagner.core"]), its Lua directory is put first on package.path and
 * `wagner = require "wagner"; help = wagner.help` runs before any user code; --help and
 * --version; running stdin as a script exits non-zero on error; the traceback is added to
 * error objects with __tostring too; Ctrl-C also raises the engine's interrupt flag (C loops
 * poll it), restores any hook the user had set, and does not fall back to the default
 * action until the third press in one call, so the REPL survives repeated presses.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "lauxlib.h"
#include "lua.h"
#include "lualib.h"

#include "app.h"
#include "wagner/status.h"

#ifndef WG_VERSION
#define WG_VERSION "unknown"
#endif
#ifndef WG_LUA_SRC_DIR
#define WG_LUA_SRC_DIR ""
#endif
#ifndef WG_LUA_INSTALL_DIR
#define WG_LUA_INSTALL_DIR "/usr/local/share/wagner/lua"
#endif
#ifndef LUA_IGMARK
#define LUA_IGMARK "-"
#endif

#define LUA_INIT_VAR "LUA_INIT"
#define LUA_INITVARVERSION LUA_INIT_VAR LUA_VERSUFFIX

/* The engine's Lua entry point (engine/bind/l_wagner.c). */
int luaopen_wagner_core(lua_State *L);

const char *wg_app_progname = WG_PROGNAME;

/* {====================================================================== Ctrl-C
 * The SIGINT handler does only async-signal-safe things: it sets sig_atomic_t flags, calls
 * wg_interrupt_request() (which sets one) and lua_sethook(), which Lua allows from a signal
 * handler. The hook raises "interrupted!" at the next Lua instruction or return; C loops of
 * the engine see wg_interrupted() and return WG_EINTR. Both stay armed until the call ends
 * (clear_interrupt), so a script that catches the error cannot carry on computing. */

static lua_State *globalL = NULL;
static volatile sig_atomic_t sig_incall = 0;   /* a protected call is running */
static volatile sig_atomic_t sig_count = 0;    /* SIGINTs received during this call */
static volatile sig_atomic_t sig_atprompt = 0; /* SIGINT received outside a call */
static int sig_keep = 0;                       /* REPL: keep the handler between calls */

/* The user's hook (debug.sethook), saved when an interrupt replaces it. */
static lua_Hook saved_hook = NULL;
static int saved_mask = 0;
static int saved_count = 0;

static void setsignal(int sig, void (*handler)(int)) {
  struct sigaction sa;
  sa.sa_handler = handler;
  sa.sa_flags = 0; /* no SA_RESTART: a blocking read or select returns EINTR */
  sigemptyset(&sa.sa_mask);
  sigaction(sig, &sa, NULL);
}

/* Hook set by the signal handler: puts back the user's hook and raises the error. */
static void lstop(lua_State *L, lua_Debug *ar) {
  (void)ar;
  lua_sethook(L, saved_hook, saved_mask, saved_count);
  luaL_error(L, "interrupted!");
}

/* The hook fires at the next Lua instruction or function return (`return io.read()` is a
 * tail call: no instruction of the chunk runs after it). Unlike lua.c it does not fire on
 * calls: an engine function that stopped on wg_interrupted() raises its own error
 * ("cont.lco: interrupted at step 37"), and a call hook would replace that message with
 * "interrupted!" on entering the message handler (which removes the hook first thing). */
static void laction(int i) {
  static const char hatch[] = "\nwagner: third interrupt, terminating\n";
  int flag = LUA_MASKRET | LUA_MASKCOUNT;
  if (!sig_incall) { /* at the prompt: repl.c discards the input line */
    sig_atprompt = 1;
    return;
  }
  sig_count = sig_count + 1;
  if (sig_count >= 3) { /* escape hatch: C code that never polls the flag */
    ssize_t w = write(STDERR_FILENO, hatch, sizeof hatch - 1);
    (void)w;
    setsignal(i, SIG_DFL);
    raise(i); /* blocked until this handler returns, then terminates */
    return;
  }
  wg_interrupt_request();
  if (globalL != NULL) {
    if (lua_gethook(globalL) != lstop) {
      saved_hook = lua_gethook(globalL);
      saved_mask = lua_gethookmask(globalL);
      saved_count = lua_gethookcount(globalL);
    }
    lua_sethook(globalL, lstop, flag, 1);
  }
}

/* After a call: no interrupt may leak into the next one. */
static void clear_interrupt(lua_State *L) {
  if (lua_gethook(L) == lstop) lua_sethook(L, saved_hook, saved_mask, saved_count);
  saved_hook = NULL;
  saved_mask = saved_count = 0;
  wg_interrupt_clear();
  sig_count = 0;
}

void wg_app_sigint_persistent(int on) {
  sig_keep = on;
  sig_atprompt = 0;
  setsignal(SIGINT, on ? laction : SIG_DFL);
}

int wg_app_prompt_interrupted(void) {
  int r = sig_atprompt != 0;
  sig_atprompt = 0;
  return r;
}

void wg_app_prompt_interrupt_clear(void) { sig_atprompt = 0; }

/* }====================================================================== */

/* {====================================================================== messages */

static void print_usage(FILE *f, const char *badoption) {
  if (badoption != NULL) {
    fprintf(f, "%s: ", WG_PROGNAME);
    if (badoption[1] == 'e' || badoption[1] == 'l')
      fprintf(f, "'%s' needs argument\n", badoption);
    else
      fprintf(f, "unrecognized option '%s'\n", badoption);
  }
  fprintf(f,
          "usage: %s [options] [script [args]]\n"
          "Available options are:\n"
          "  -e stat   execute string 'stat'\n"
          "  -i        enter interactive mode after executing 'script'\n"
          "  -l mod    require library 'mod' into global 'mod'\n"
          "  -l g=mod  require library 'mod' into global 'g'\n"
          "  -v        show version information (also --version)\n"
          "  -E        ignore environment variables\n"
          "  -W        turn warnings on\n"
          "  -h        show this help (also --help)\n"
          "  --        stop handling options\n"
          "  -         stop handling options and execute stdin\n",
          WG_PROGNAME);
  if (badoption == NULL) {
    fprintf(f,
            "Without a script and with a terminal on stdin, starts the REPL; with stdin\n"
            "not a terminal, runs stdin as a script.\n"
            "Environment: WAGNER_LUA_DIR (the Lua library directory), WAGNER_HISTORY\n"
            "(the REPL history file, default ~/.wagner_history; empty: none),\n"
            "LUA_INIT, LUA_PATH, LUA_CPATH (as for lua). -E ignores them all.\n"
            "Line editing: %s\n",
            wg_repl_lineedit());
  }
  fflush(f);
}

void wg_app_message(const char *pname, const char *msg) {
  fflush(stdout);
  if (pname) lua_writestringerror("%s: ", pname);
  lua_writestringerror("%s\n", msg);
}

int wg_app_report(lua_State *L, int status) {
  if (status != LUA_OK) {
    const char *msg = lua_tostring(L, -1);
    if (msg == NULL) msg = "(error message not a string)";
    wg_app_message(wg_app_progname, msg);
    lua_pop(L, 1);
  }
  return status;
}

/* Message handler of every chunk: the message (or its __tostring) plus a traceback. */
static int msghandler(lua_State *L) {
  const char *msg;
  if (lua_gethook(L) == lstop) /* the error ends the call: keep its own message */
    lua_sethook(L, saved_hook, saved_mask, saved_count);
  msg = lua_tostring(L, 1);
  if (msg == NULL) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING)
      msg = lua_tostring(L, -1);
    else
      msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  }
  luaL_traceback(L, L, msg, 1);
  return 1;
}

int wg_app_docall(lua_State *L, int narg, int nres) {
  int status;
  int base = lua_gettop(L) - narg;
  lua_pushcfunction(L, msghandler);
  lua_insert(L, base);
  globalL = L;
  sig_count = 0;
  sig_incall = 1;
  if (!sig_keep) setsignal(SIGINT, laction);
  status = lua_pcall(L, narg, nres, base);
  if (!sig_keep) setsignal(SIGINT, SIG_DFL);
  sig_incall = 0;
  clear_interrupt(L);
  lua_remove(L, base);
  return status;
}

void wg_app_print_version(void) {
  static const char version[] = "Wagner " WG_VERSION " (" LUA_RELEASE ")";
  lua_writestring(version, sizeof version - 1);
  lua_writeline();
}

/* }====================================================================== */

/* {====================================================================== chunks */

/* arg[0] is the script, arguments after it positive, interpreter arguments negative; with
 * no script, arg[0] is the interpreter (lua.c's rule). */
static void createargtable(lua_State *L, char **argv, int argc, int script) {
  int i, narg;
  narg = argc - (script + 1);
  lua_createtable(L, narg > 0 ? narg : 0, script + 1);
  for (i = 0; i < argc; i++) {
    lua_pushstring(L, argv[i]);
    lua_rawseti(L, -2, i - script);
  }
  lua_setglobal(L, "arg");
}

static int dochunk(lua_State *L, int status) {
  if (status == LUA_OK) status = wg_app_docall(L, 0, 0);
  return wg_app_report(L, status);
}

static int dofile(lua_State *L, const char *name) { return dochunk(L, luaL_loadfile(L, name)); }

static int dostring(lua_State *L, const char *s, const char *name) {
  return dochunk(L, luaL_loadbuffer(L, s, strlen(s), name));
}

/* -l globname[=modname]: globname = require(modname); "mod-v2" alone sets global "mod". */
static int dolibrary(lua_State *L, const char *arg) {
  int status;
  size_t len = strlen(arg);
  const char *eq = strchr(arg, '=');
  const char *modname = eq ? eq + 1 : arg;
  size_t globlen = eq ? (size_t)(eq - arg) : len;
  if (eq == NULL) {
    const char *suffix = strchr(arg, *LUA_IGMARK);
    if (suffix != NULL) globlen = (size_t)(suffix - arg);
  }
  lua_getglobal(L, "require");
  lua_pushstring(L, modname);
  status = wg_app_docall(L, 1, 1);
  if (status == LUA_OK) {
    lua_pushlstring(L, arg, globlen);
    lua_insert(L, -2);
    lua_setglobal(L, lua_tostring(L, -2));
    lua_pop(L, 1);
  }
  return wg_app_report(L, status);
}

static int pushargs(lua_State *L) {
  int i, n;
  if (lua_getglobal(L, "arg") != LUA_TTABLE) luaL_error(L, "'arg' is not a table");
  n = (int)luaL_len(L, -1);
  luaL_checkstack(L, n + 3, "too many arguments to script");
  for (i = 1; i <= n; i++) lua_rawgeti(L, -i, i);
  lua_remove(L, -i);
  return n;
}

static int handle_script(lua_State *L, char **argv) {
  int status;
  const char *fname = argv[0];
  if (strcmp(fname, "-") == 0 && strcmp(argv[-1], "--") != 0) fname = NULL; /* stdin */
  status = luaL_loadfile(L, fname);
  if (status == LUA_OK) {
    int n = pushargs(L);
    status = wg_app_docall(L, n, LUA_MULTRET);
  }
  return wg_app_report(L, status);
}

static int handle_luainit(lua_State *L) {
  const char *name = "=" LUA_INITVARVERSION;
  const char *init = getenv(name + 1);
  if (init == NULL) {
    name = "=" LUA_INIT_VAR;
    init = getenv(name + 1);
  }
  if (init == NULL) return LUA_OK;
  if (init[0] == '@') return dofile(L, init + 1);
  return dostring(L, init, name);
}

/* }====================================================================== */

/* {====================================================================== the engine */

static int isdir(const char *path) {
  struct stat st;
  return path != NULL && path[0] != '\0' && stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

#ifndef WG_LUA_INSTALL_REL
#define WG_LUA_INSTALL_REL "share/lua/5.4"
#endif

/* An installed executable's own Lua folder: <prefix>/<WG_LUA_INSTALL_REL> when the program is
 * <prefix>/bin/wagner and that folder holds wagner/init.lua (so an installed copy never reads
 * the source tree it was built from, and a moved prefix still works). NULL otherwise. */
static const char *installed_lua_dir(void) {
  static char buf[4096];
  char exe[3000];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return NULL;
  exe[n] = '\0';
  char *slash = strrchr(exe, '/');
  if (slash == NULL) return NULL;
  *slash = '\0'; /* <prefix>/bin */
  slash = strrchr(exe, '/');
  if (slash == NULL || strcmp(slash, "/bin") != 0) return NULL;
  *slash = '\0'; /* <prefix> */
  if (WG_LUA_INSTALL_REL[0] == '/') snprintf(buf, sizeof buf, "%s", WG_LUA_INSTALL_REL);
  else snprintf(buf, sizeof buf, "%s/%s", exe, WG_LUA_INSTALL_REL);
  char probe[4200];
  snprintf(probe, sizeof probe, "%s/wagner/init.lua", buf);
  return access(probe, R_OK) == 0 ? buf : NULL;
}

/* The Lua library directory: $WAGNER_LUA_DIR, else an installed copy's own, else the source
 * tree (a build-tree executable), else the configured install folder. */
static const char *lua_dir(int noenv) {
  const char *d = noenv ? NULL : getenv("WAGNER_LUA_DIR");
  if (d != NULL && d[0] != '\0') return d;
  d = installed_lua_dir();
  if (d != NULL) return d;
  if (isdir(WG_LUA_SRC_DIR)) return WG_LUA_SRC_DIR;
  return WG_LUA_INSTALL_DIR;
}

/* package.preload["wagner.core"] and the library directory first on package.path. */
static void setup_engine(lua_State *L, int noenv) {
  const char *dir = lua_dir(noenv);
  luaL_getsubtable(L, LUA_REGISTRYINDEX, LUA_PRELOAD_TABLE);
  lua_pushcfunction(L, luaopen_wagner_core);
  lua_setfield(L, -2, "wagner.core");
  lua_pop(L, 1);
  if (lua_getglobal(L, "package") == LUA_TTABLE) {
    lua_getfield(L, -1, "path");
    lua_pushfstring(L, "%s/?.lua;%s/?/init.lua;%s", dir, dir,
                    lua_isstring(L, -1) ? lua_tostring(L, -1) : "");
    lua_setfield(L, -3, "path");
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

/* wagner = require "wagner"; help = wagner.help (if there is one). */
static int load_engine(lua_State *L) {
  int status;
  lua_getglobal(L, "require");
  lua_pushliteral(L, "wagner");
  status = wg_app_docall(L, 1, 1);
  if (status != LUA_OK) return wg_app_report(L, status);
  lua_pushvalue(L, -1);
  lua_setglobal(L, "wagner");
  if (lua_type(L, -1) == LUA_TTABLE) {
    if (lua_getfield(L, -1, "help") != LUA_TNIL)
      lua_setglobal(L, "help");
    else
      lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return LUA_OK;
}

/* }====================================================================== */

/* {====================================================================== options */

#define has_error 1 /* bad option */
#define has_i 2     /* -i */
#define has_v 4     /* -v, --version */
#define has_e 8     /* -e */
#define has_E 16    /* -E */
#define has_h 32    /* -h, --help */

/* Returns the option mask; *first gets the script's index (0 if none, -1 if no argv[0]) or,
 * on error, the bad option's. */
static int collectargs(char **argv, int *first) {
  int args = 0;
  int i;
  if (argv[0] == NULL) {
    *first = -1;
    return 0;
  }
  for (i = 1; argv[i] != NULL; i++) {
    *first = i;
    if (argv[i][0] != '-') return args; /* not an option: the script */
    switch (argv[i][1]) {
    case '-': /* '--', '--help', '--version' */
      if (strcmp(argv[i], "--help") == 0) {
        args |= has_h;
        break;
      }
      if (strcmp(argv[i], "--version") == 0) {
        args |= has_v;
        break;
      }
      if (argv[i][2] != '\0') return has_error;
      *first = i + 1;
      return args;
    case '\0': /* '-': the script is stdin */
      return args;
    case 'E':
      if (argv[i][2] != '\0') return has_error;
      args |= has_E;
      break;
    case 'W':
      if (argv[i][2] != '\0') return has_error;
      break;
    case 'h':
      if (argv[i][2] != '\0') return has_error;
      args |= has_h;
      break;
    case 'i':
      args |= has_i; /* -i implies -v */
      /* FALLTHROUGH */
    case 'v':
      if (argv[i][2] != '\0') return has_error;
      args |= has_v;
      break;
    case 'e':
      args |= has_e;
      /* FALLTHROUGH */
    case 'l': /* both need an argument */
      if (argv[i][2] == '\0') {
        i++;
        if (argv[i] == NULL || argv[i][0] == '-') return has_error;
      }
      break;
    default:
      return has_error;
    }
  }
  *first = 0; /* no script */
  return args;
}

/* Runs -e and -l in order (and -W); 0 if one of them fails. */
static int runargs(lua_State *L, char **argv, int n) {
  int i;
  for (i = 1; i < n; i++) {
    int option = argv[i][1];
    switch (option) {
    case 'e':
    case 'l': {
      int status;
      const char *extra = argv[i] + 2;
      if (*extra == '\0') extra = argv[++i];
      status = (option == 'e') ? dostring(L, extra, "=(command line)") : dolibrary(L, extra);
      if (status != LUA_OK) return 0;
      break;
    }
    case 'W':
      lua_warning(L, "@on", 0);
      break;
    default:
      break;
    }
  }
  return 1;
}

/* }====================================================================== */

/* Everything runs here, in protected mode. Returns true (pushed) on success. */
/* `wagner test [options] [DIR|FILE ...]`: the user's regression suites (lua/wagner/testing.lua).
 * A script named "test" runs as ./test. */
static int run_tests(lua_State *L, int argc, char **argv) {
  luaL_openlibs(L);
  setup_engine(L, 0);
  createargtable(L, argv, argc, 1);
  lua_gc(L, LUA_GCRESTART);
  lua_gc(L, LUA_GCGEN, 0, 0);
  if (load_engine(L) != LUA_OK) return 0;
  lua_getglobal(L, "require");
  lua_pushliteral(L, "wagner.testing");
  if (wg_app_report(L, wg_app_docall(L, 1, 1)) != LUA_OK) return 0;
  lua_getfield(L, -1, "main");
  lua_getglobal(L, "arg");
  if (wg_app_report(L, wg_app_docall(L, 1, 1)) != LUA_OK) return 0;
  return 1; /* main's result: true when every check passed */
}

static int pmain(lua_State *L) {
  int argc = (int)lua_tointeger(L, 1);
  char **argv = (char **)lua_touserdata(L, 2);
  int script;
  int args = collectargs(argv, &script);
  int optlim = (script > 0) ? script : argc;
  int noenv;
  luaL_checkversion(L);
  if (argv[0] != NULL && argv[1] != NULL && strcmp(argv[1], "test") == 0)
    return run_tests(L, argc, argv);
  if (args == has_error) {
    print_usage(stderr, argv[script]);
    return 0;
  }
  if (args & has_h) {
    print_usage(stdout, NULL);
    lua_pushboolean(L, 1);
    return 1;
  }
  if (args & has_v) wg_app_print_version();
  noenv = (args & has_E) != 0;
  if (noenv) {
    lua_pushboolean(L, 1);
    lua_setfield(L, LUA_REGISTRYINDEX, "LUA_NOENV");
  }
  luaL_openlibs(L);
  setup_engine(L, noenv);
  createargtable(L, argv, argc, script);
  lua_gc(L, LUA_GCRESTART);
  lua_gc(L, LUA_GCGEN, 0, 0);
  if (load_engine(L) != LUA_OK) return 0;
  if (!noenv && handle_luainit(L) != LUA_OK) return 0;
  if (!runargs(L, argv, optlim)) return 0;
  if (script > 0 && handle_script(L, argv + script) != LUA_OK) return 0;
  if (args & has_i) {
    wg_repl_run(L, noenv);
  } else if (script < 1 && !(args & (has_e | has_v))) {
    if (isatty(STDIN_FILENO)) {
      wg_app_print_version();
      wg_repl_run(L, noenv);
    } else if (dofile(L, NULL) != LUA_OK) { /* stdin as a script */
      return 0;
    }
  }
  lua_pushboolean(L, 1);
  return 1;
}

int main(int argc, char **argv) {
  int status, result;
  lua_State *L = luaL_newstate();
  if (L == NULL) {
    wg_app_message(WG_PROGNAME, "cannot create state: not enough memory");
    return EXIT_FAILURE;
  }
  lua_gc(L, LUA_GCSTOP);
  lua_pushcfunction(L, &pmain);
  lua_pushinteger(L, argc);
  lua_pushlightuserdata(L, argv);
  status = lua_pcall(L, 2, 1, 0);
  result = lua_toboolean(L, -1);
  wg_app_report(L, status);
  lua_close(L);
  fflush(stdout);
  return (result && status == LUA_OK) ? EXIT_SUCCESS : EXIT_FAILURE;
}
