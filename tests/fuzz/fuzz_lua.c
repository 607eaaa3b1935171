/* libFuzzer harness for the readers reached from Lua (tests/fuzz/readers.lua): one lua_State per
 * process with the engine's compiled core preloaded (package.preload["wagner.core"]) and
 * package.path on the source tree's lua/ folder, as the stock interpreter would see it. Each
 * input is written to a scratch file and readers[WG_FUZZ_READER].read(path) is called under
 * lua_pcall: a Lua error is a refusal (fine); a crash, a leak, a sanitizer report or a hang is a
 * finding. A full collection after every input runs the __gc paths of what the reader made.
 *
 * Coverage: the engine's C code is instrumented (-fsanitize=fuzzer-no-link), the Lua code the
 * readers run (lua/wagner, dkjson) is not; a line hook on the main thread feeds pairs of
 * consecutive (source, line) into libFuzzer's extra counters, so a mutation that reaches new Lua
 * lines of a reader is kept as well. (Coroutines, such as the one wagner.data.load runs a data
 * file in, have hooks of their own and are not counted.) */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>

#include "fuzz_common.h"

#ifndef WG_FUZZ_READER
#error "WG_FUZZ_READER (the name of the reader in readers.lua) must be defined"
#endif
#ifndef WG_FUZZ_LUA_DIR
#error "WG_FUZZ_LUA_DIR (the source tree's lua/ folder) must be defined"
#endif
#ifndef WG_FUZZ_DIR
#error "WG_FUZZ_DIR (the folder of readers.lua) must be defined"
#endif

int luaopen_wagner_core(lua_State *L);
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* libFuzzer reads (and clears before every input) the counters of this section */
#define WG_LUA_EDGES 65536u
__attribute__((used, section("__libfuzzer_extra_counters"))) static uint8_t lua_edges[WG_LUA_EDGES];
static uint32_t prev_loc;

static void line_hook(lua_State *L, lua_Debug *ar) {
  if (!lua_getinfo(L, "S", ar) || ar->source == NULL) return;
  /* the chunk name's address identifies the chunk: the readers' chunks are loaded once and
   * stay (package.loaded), so the address is stable for the whole run */
  uint64_t h = ((uint64_t)(uintptr_t)ar->source ^ ((uint64_t)(uint32_t)ar->currentline << 40)) *
               0x9E3779B97F4A7C15u;
  uint32_t loc = (uint32_t)(h >> 48);
  lua_edges[(loc ^ prev_loc) % WG_LUA_EDGES]++;
  prev_loc = loc >> 1;
}

/* Refusals (and the errors of the calls readers.lua makes on what was read, wg_fuzz_note),
 * and those whose message names no function (a raw Lua runtime error such as
 * "cont.lua:140: attempt to index a nil value"): counted, the first distinct ones kept, and
 * printed at exit as "fuzz_lua(<reader>): refusals N, naming no function M" (issue 13 asks that
 * every error name its function; these are findings for that work, not failures here). */
#define WG_MAX_UNNAMED 16
static long refusals, unnamed;
static char *unnamed_msg[WG_MAX_UNNAMED];
static long unnamed_count[WG_MAX_UNNAMED];

static int names_function(const char *m) {
  /* skip the position "<chunk>:<line>: " that error() adds */
  const char *p = strstr(m, ": ");
  if (p != NULL && p > m && p[-1] >= '0' && p[-1] <= '9') m = p + 2;
  static const char *const prefixes[] = {"wagner.", "Branch:", "RBF:", "NARX:", "Model:",
                                         "Matrix:", "Trajectory:", NULL};
  for (int i = 0; prefixes[i] != NULL; i++)
    if (strncmp(m, prefixes[i], strlen(prefixes[i])) == 0) return 1;
  return 0;
}

static void note_refusal(const char *msg, const char *path) {
  refusals++;
  if (names_function(msg)) return;
  unnamed++;
  char buf[512];
  const char *hit = strstr(msg, path); /* the scratch file's name changes with the pid */
  if (hit != NULL)
    snprintf(buf, sizeof buf, "%.*s<input>%s", (int)(hit - msg), msg, hit + strlen(path));
  else
    snprintf(buf, sizeof buf, "%s", msg);
  for (int i = 0; i < WG_MAX_UNNAMED; i++) {
    if (unnamed_msg[i] == NULL) {
      unnamed_msg[i] = strdup(buf);
      unnamed_count[i] = 1;
      return;
    }
    if (strcmp(unnamed_msg[i], buf) == 0) {
      unnamed_count[i]++;
      return;
    }
  }
}

static void print_refusals(void) {
  fprintf(stderr, "fuzz_lua(%s): refusals %ld, naming no function %ld\n", WG_FUZZ_READER,
          refusals, unnamed);
  for (int i = 0; i < WG_MAX_UNNAMED && unnamed_msg[i] != NULL; i++)
    fprintf(stderr, "fuzz_lua(%s): unnamed x%ld: %s\n", WG_FUZZ_READER, unnamed_count[i],
            unnamed_msg[i]);
}

static const char *scratch_path; /* the current input's file */

/* wg_fuzz_note(msg): readers.lua reports the errors of what it does with a result it read */
static int l_note(lua_State *L) {
  note_refusal(luaL_tolstring(L, 1, NULL), scratch_path != NULL ? scratch_path : "");
  return 0;
}

static lua_State *Lstate;
static int read_ref = LUA_NOREF;
static char ext[16];
static int show_errors; /* WG_FUZZ_SHOW_ERRORS=1: print every refusal (to triage a corpus) */

static void die(const char *what) {
  fprintf(stderr, "fuzz_lua(%s): %s\n", WG_FUZZ_READER, what);
  abort();
}

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  lua_State *L = luaL_newstate();
  if (L == NULL) die("cannot create a Lua state");
  luaL_openlibs(L);
  lua_register(L, "wg_fuzz_note", l_note);
  luaL_getsubtable(L, LUA_REGISTRYINDEX, LUA_PRELOAD_TABLE);
  lua_pushcfunction(L, luaopen_wagner_core);
  lua_setfield(L, -2, "wagner.core");
  lua_pop(L, 1);
  /* the source tree first, then the interpreter's default path (dkjson) */
  lua_getglobal(L, "package");
  lua_getfield(L, -1, "path");
  lua_pushfstring(L, "%s/?.lua;%s/?/init.lua;%s/?.lua;%s", WG_FUZZ_LUA_DIR, WG_FUZZ_LUA_DIR,
                  WG_FUZZ_DIR, lua_tostring(L, -1));
  lua_setfield(L, -3, "path");
  lua_pop(L, 2);
  lua_getglobal(L, "require");
  lua_pushstring(L, "readers");
  if (lua_pcall(L, 1, 1, 0) != LUA_OK) die(lua_tostring(L, -1));
  if (lua_getfield(L, -1, WG_FUZZ_READER) != LUA_TTABLE) die("no such reader in readers.lua");
  if (lua_getfield(L, -1, "ext") != LUA_TSTRING) die("the reader has no ext");
  snprintf(ext, sizeof ext, "%s", lua_tostring(L, -1));
  lua_pop(L, 1);
  if (lua_getfield(L, -1, "read") != LUA_TFUNCTION) die("the reader has no read function");
  read_ref = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_settop(L, 0);
  const char *nocov = getenv("WG_FUZZ_NO_LUA_COVERAGE"); /* =1: C coverage only (faster) */
  if (nocov == NULL || nocov[0] != '1') lua_sethook(L, line_hook, LUA_MASKLINE, 0);
  const char *show = getenv("WG_FUZZ_SHOW_ERRORS");
  show_errors = show != NULL && show[0] == '1';
  atexit(print_refusals);
  Lstate = L;
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  lua_State *L = Lstate;
  const char *path = wg_fuzz_file(data, size, ext);
  scratch_path = path;
  prev_loc = 0;
  lua_rawgeti(L, LUA_REGISTRYINDEX, read_ref);
  lua_pushstring(L, path);
  if (lua_pcall(L, 1, 0, 0) != LUA_OK) { /* an error is a refusal */
    const char *msg = luaL_tolstring(L, -1, NULL);
    note_refusal(msg, path);
    if (show_errors) fprintf(stderr, "fuzz_lua(%s): %s\n", WG_FUZZ_READER, msg);
  }
  lua_settop(L, 0);
  lua_gc(L, LUA_GCCOLLECT);
  return 0;
}
