/* Model data files run in a sandbox of their own (core.load_data, used by wagner.data.load).
 *
 * A data file is a Lua chunk that returns a table. It runs in a separate lua_State that has no
 * libraries at all: no io, os, require or load, and no string metatable, so ("x"):rep(1e9) and
 * backtracking patterns are out of reach. That state's allocator refuses memory past a limit,
 * so `s = s .. s` stops with an error. A count hook stops it past an instruction budget or a
 * wall-clock limit. Only text is loaded, never bytecode. The returned value (tables, numbers,
 * strings, booleans; shared subtables stay shared) is copied into the caller's state, and the
 * sandbox is closed.
 */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "l_util.h"

typedef struct sandbox {
  lua_State *S; /* closed by the box's __gc (or explicitly), so every error path frees it */
  size_t used, limit;
  int mem_hit, budget_hit, time_hit;
  long long instructions, budget;
  double deadline;
} sandbox;

#define HOOK_EVERY 10000

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void *sb_alloc(void *ud, void *ptr, size_t osize, size_t nsize) {
  sandbox *sb = ud;
  size_t old = ptr ? osize : 0; /* with ptr == NULL, osize is the object's type, not a size */
  if (nsize == 0) {
    free(ptr);
    sb->used -= old;
    return NULL;
  }
  if (nsize > old && nsize - old > sb->limit - sb->used) {
    sb->mem_hit = 1;
    return NULL;
  }
  void *p = realloc(ptr, nsize);
  if (p == NULL) return NULL;
  sb->used = sb->used - old + nsize;
  return p;
}

static void sb_hook(lua_State *S, lua_Debug *ar) {
  (void)ar;
  sandbox *sb = *(sandbox **)lua_getextraspace(S);
  sb->instructions += HOOK_EVERY;
  if (sb->instructions > sb->budget) {
    sb->budget_hit = 1;
    luaL_error(S, "instruction budget exceeded");
  }
  if (now() > sb->deadline) {
    sb->time_hit = 1;
    luaL_error(S, "wall-clock limit exceeded");
  }
}

static void sb_close(sandbox *sb) {
  if (sb->S) lua_close(sb->S);
  sb->S = NULL;
}

static int sb_gc(lua_State *L) {
  sb_close(luaL_checkudata(L, 1, "wagner.DataSandbox"));
  return 0;
}

#define MAX_DEPTH 200

/* Copies the value at the top of S onto L. seen (at L's index `seen`) maps the sandbox's
 * tables (light userdata of their address) to their copies. Returns NULL or an error text
 * (static, or pushed on nothing: path goes into buf). */
static const char *copy_value(lua_State *S, lua_State *L, int seen, int depth, char *path,
                              size_t plen, size_t cap) {
  switch (lua_type(S, -1)) {
    case LUA_TNIL: lua_pushnil(L); return NULL;
    case LUA_TBOOLEAN: lua_pushboolean(L, lua_toboolean(S, -1)); return NULL;
    case LUA_TNUMBER:
      if (lua_isinteger(S, -1)) lua_pushinteger(L, lua_tointeger(S, -1));
      else lua_pushnumber(L, lua_tonumber(S, -1));
      return NULL;
    case LUA_TSTRING: {
      size_t n;
      const char *s = lua_tolstring(S, -1, &n);
      lua_pushlstring(L, s, n);
      return NULL;
    }
    case LUA_TTABLE: break;
    default: return lua_typename(S, lua_type(S, -1));
  }
  if (depth > MAX_DEPTH) return "nesting";
  if (!lua_checkstack(S, 4)) return "nesting";
  luaL_checkstack(L, 6, "data file copy");
  const void *id = lua_topointer(S, -1);
  lua_pushlightuserdata(L, (void *)id);
  if (lua_rawget(L, seen) != LUA_TNIL) return NULL; /* shared or cyclic: the same copy */
  lua_pop(L, 1);
  lua_newtable(L);
  lua_pushlightuserdata(L, (void *)id);
  lua_pushvalue(L, -2);
  lua_rawset(L, seen);
  lua_pushnil(S);
  while (lua_next(S, -2) != 0) {
    /* key at -2, value at -1 in S */
    size_t add = 0;
    if (lua_type(S, -2) == LUA_TSTRING)
      add = (size_t)snprintf(path + plen, cap - plen, ".%s", lua_tostring(S, -2));
    else if (lua_type(S, -2) == LUA_TNUMBER && lua_isinteger(S, -2))
      add = (size_t)snprintf(path + plen, cap - plen, "[%lld]", (long long)lua_tointeger(S, -2));
    else
      add = (size_t)snprintf(path + plen, cap - plen, "[?]");
    size_t nlen = plen + add < cap ? plen + add : cap - 1;
    lua_pushvalue(S, -2); /* the key, on top */
    const char *e = copy_value(S, L, seen, depth + 1, path, nlen, cap);
    lua_pop(S, 1);
    if (e) return e;
    e = copy_value(S, L, seen, depth + 1, path, nlen, cap);
    if (e) return e;
    lua_rawset(L, -3);
    lua_pop(S, 1); /* the value */
    path[plen] = '\0';
  }
  return NULL;
}

/* core.load_data(text, file, {max_bytes_memory =, max_instructions =, max_seconds =}) -> value */
static int l_load_data(lua_State *L) {
  const char *fn = "wagner.data.load";
  size_t len;
  const char *text = luaL_checklstring(L, 1, &len);
  const char *file = luaL_checkstring(L, 2);
  luaL_checktype(L, 3, LUA_TTABLE);
  lua_Integer mem = wg_optinteger(L, 3, "max_memory", 64 * 1024 * 1024, fn);
  lua_Integer budget = wg_optinteger(L, 3, "max_instructions", 50 * 1000 * 1000, fn);
  double secs = wg_optnumber(L, 3, "max_seconds", 10.0, fn);
  if (mem < 16 * 1024) return wg_error(L, fn, "data.max_memory must be >= 16384 bytes, got %lld", (long long)mem);
  if (budget < 0) return wg_error(L, fn, "data.max_instructions must be >= 0, got %lld", (long long)budget);
  if (!(secs >= 0)) return wg_error(L, fn, "data.max_seconds must be >= 0, got %g", secs);
  sandbox *sb = lua_newuserdatauv(L, sizeof *sb, 0); /* owned by L: freed on any error */
  memset(sb, 0, sizeof *sb);
  if (luaL_newmetatable(L, "wagner.DataSandbox")) {
    lua_pushcfunction(L, sb_gc);
    lua_setfield(L, -2, "__gc");
  }
  lua_setmetatable(L, -2);
  sb->limit = (size_t)mem;
  sb->budget = budget;
  sb->deadline = now() + secs;
  lua_State *S = sb->S = lua_newstate(sb_alloc, sb);
  if (S == NULL) return wg_error(L, fn, "cannot create the sandbox for '%s' (memory)", file);
  *(sandbox **)lua_getextraspace(S) = sb;
  char chunkname[512];
  snprintf(chunkname, sizeof chunkname, "@%s", file);
  int st = luaL_loadbufferx(S, text, len, chunkname, "t");
  if (st == LUA_OK) {
    /* an empty environment of its own */
    lua_newtable(S);
    lua_setupvalue(S, -2, 1);
    lua_sethook(S, sb_hook, LUA_MASKCOUNT, HOOK_EVERY);
    st = lua_pcall(S, 0, 1, 0);
    lua_sethook(S, NULL, 0, 0);
  }
  if (st != LUA_OK) {
    char msg[400];
    const char *m = lua_tostring(S, -1);
    snprintf(msg, sizeof msg, "%s", m ? m : "(no message)");
    int memh = sb->mem_hit, bh = sb->budget_hit, th = sb->time_hit;
    sb_close(sb);
    if (memh)
      return wg_error(L, fn, "'%s' needs more than the %lld bytes of memory a data file may use "
                      "(wagner.data.max_memory)", file, (long long)mem);
    if (bh)
      return wg_error(L, fn, "'%s' ran past the budget of %lld instructions (a data file must be "
                      "a plain table; wagner.data.max_instructions)", file, (long long)budget);
    if (th)
      return wg_error(L, fn, "'%s' ran past the %g s wall-clock limit of data files "
                      "(wagner.data.max_seconds)", file, secs);
    return wg_error(L, fn, "'%s' is not a valid data file: %s", file, msg);
  }
  if (lua_type(S, -1) != LUA_TTABLE) {
    const char *t = luaL_typename(S, -1);
    char tn[32];
    snprintf(tn, sizeof tn, "%s", t);
    sb_close(sb);
    return wg_error(L, fn, "'%s' must return a table, got %s", file, tn);
  }
  lua_newtable(L);
  int seen = lua_gettop(L);
  char path[256] = "$";
  const char *e = copy_value(S, L, seen, 0, path, 1, sizeof path);
  if (e) {
    char p[256], what[32];
    snprintf(p, sizeof p, "%s", path);
    snprintf(what, sizeof what, "%s", e);
    sb_close(sb);
    if (strcmp(what, "nesting") == 0)
      return wg_error(L, fn, "'%s' nests tables deeper than %d levels (at %s)", file, MAX_DEPTH, p);
    return wg_error(L, fn, "'%s' returns a %s at %s: a data file holds only tables, numbers, "
                    "strings and booleans", file, what, p);
  }
  sb_close(sb);
  return 1;
}

void wg_open_data(lua_State *L, int core) {
  lua_pushcfunction(L, l_load_data);
  lua_setfield(L, core, "load_data");
}
