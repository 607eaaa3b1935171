#!/usr/bin/env bash
# Installs the build into a temporary prefix (cmake --install) and uses the installed copy the
# way a user would: a C program built with pkg-config against libwagner (shared, then static),
# a Lua script in the stock lua5.4 interpreter, and the installed wagner executable, which
# must read its own Lua files and models, not the source tree's.
#   tests/install/run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null

export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
libdir=$(realpath "$(pkg-config --variable=libdir wagner)")
[ "$(pkg-config --modversion wagner)" = "$(sed -n 's/^project(wagner VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")" ] ||
  { echo "wagner.pc has the wrong version"; exit 1; }

# a C program against the installed headers and library
cat > "$prefix/prog.c" <<'C'
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include "wagner/mat.h"
#include "wagner/status.h"
int main(void) {
  wg_err err;
  wg_mat *A = wg_mat_new(2, 2, WG_REAL, &err);
  if (!A) return 2;
  WG_AT(A, 0, 0) = 4, WG_AT(A, 0, 1) = 1, WG_AT(A, 1, 0) = 2, WG_AT(A, 1, 1) = 3;
  double complex d;
  if (wg_la_det(A, &d, &err) != WG_OK) return 3;
  wg_mat_free(A);
  printf("det %.12g %s\n", creal(d), wg_strerror(WG_ESINGULAR));
  return fabs(creal(d) - 10.0) < 1e-12 ? 0 : 4;
}
C
cc -o "$prefix/prog" "$prefix/prog.c" $(pkg-config --cflags --libs wagner)
out=$(LD_LIBRARY_PATH="$libdir" "$prefix/prog")
[ "$out" = "det 10 matrix is singular" ] || { echo "shared: $out"; exit 1; }
# (ldd's output is read whole: `ldd | grep -q` under pipefail fails when grep stops reading early)
deps=$(LD_LIBRARY_PATH="$libdir" ldd "$prefix/prog")
case "$deps" in
  *"$libdir/libwagner.so"*) ;;
  *) echo "prog is not linked to the installed libwagner.so:"; echo "$deps"; exit 1 ;;
esac
cc -o "$prefix/prog_static" "$prefix/prog.c" -I"$prefix/include" "$libdir/libwagner.a" \
   $(pkg-config --libs --static wagner | sed "s/-lwagner//")
out=$("$prefix/prog_static")
[ "$out" = "det 10 matrix is singular" ] || { echo "static: $out"; exit 1; }

# the Lua module in the stock interpreter, from the prefix's standard Lua folders
lpath="$prefix/share/lua/5.4/?.lua;$prefix/share/lua/5.4/?/init.lua;;"
cpath="$prefix/lib/lua/5.4/?.so;;"
out=$(cd "$prefix" && LUA_PATH="$lpath" LUA_CPATH="$cpath" lua5.4 -e '
  local wg = require "wagner"
  local sec = wg.model.section(wg.data.load("lee_airfoil"))
  local r = wg.flutter.p(sec, { V = wg.linspace(5, 7.5, 26) })
  io.write(string.format("%.4f ", r.flutter[1].V), package.searchpath("wagner.data", package.path), " ",
           wg.data.models_dir())')
case "$out" in
  "6.2851 $prefix/share/lua/5.4/wagner/data.lua $prefix/share/wagner/models") ;;
  *) echo "lua5.4: $out"; exit 1 ;;
esac

# the installed executable reads the installed Lua files, even with the source tree present
out=$(cd "$prefix" && env -u LUA_PATH -u LUA_CPATH "$prefix/bin/wagner" -e '
  io.write(package.searchpath("wagner.init", package.path), " ", wagner.data.models_dir(), " ",
           #wagner.data.load("lee_airfoil").source > 0 and "ok" or "no")')
[ "$out" = "$prefix/share/lua/5.4/wagner/init.lua $prefix/share/wagner/models ok" ] || { echo "wagner: $out"; exit 1; }

# the rest of the layout
for f in include/wagner/mat.h share/man/man1/wagner.1 share/doc/wagner/api.md share/wagner/models/goland/goland.op4; do
  [ -f "$prefix/$f" ] || { echo "missing $f"; exit 1; }
done
man -l "$prefix/share/man/man1/wagner.1" >/dev/null 2>&1 || groff -man -Tutf8 "$prefix/share/man/man1/wagner.1" >/dev/null 2>&1 ||
  grep -q '^\.TH WAGNER 1' "$prefix/share/man/man1/wagner.1"
# the rockspec: valid Lua with the fields LuaRocks needs, its CMake variables known to CMakeLists
spec=$(ls "$src"/wagner-*.rockspec)
lua5.4 - "$spec" "$(pkg-config --modversion wagner)" "$src/CMakeLists.txt" <<'LUA'
local env = {}
assert(loadfile(arg[1], "t", env))()
assert(env.package == "wagner" and env.rockspec_format == "3.0", "package/format")
assert(env.version:match("^" .. arg[2]:gsub("%.", "%%.") .. "%-%d+$"), "version " .. env.version)
assert(env.build.type == "cmake", "build type")
local cm = io.open(arg[3]):read("a")
for k in pairs(env.build.variables) do
  assert(k:match("^CMAKE_") or cm:find(k, 1, true), "unknown CMake variable " .. k)
end
LUA
echo "install: 1 passed, 0 failed"
