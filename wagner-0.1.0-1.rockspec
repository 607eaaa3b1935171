-- LuaRocks: builds the Wagner module (the C core and the Lua layer) with the system's libraries
-- through CMake, installing the Lua files in the rock's LUADIR and wagner/core.so in its LIBDIR.
-- From a checkout: `luarocks make wagner-0.1.0-1.rockspec`. The Debian packages of README.md
-- (bootstrap.sh) must be installed first.
rockspec_format = "3.0"
package = "wagner"
version = "0.1.0-1"
source = {
  url = "git+file://.", -- a local checkout; `luarocks make` builds the folder it runs in
}
description = {
  summary = "Nonlinear aeroelastic analysis: flutter, limit cycles and their bifurcations",
  detailed = [[
Wagner computes flutter (p, p-k, k methods), divergence and control reversal, rational function
approximations, time histories of systems with structural and aerodynamic nonlinearities,
limit cycle oscillations and their bifurcations by numerical continuation, Hopf normal forms and
aerodynamic reduced-order models. The numerics are C on LAPACK/BLAS and SUNDIALS.]],
  license = "MIT",
}
dependencies = {
  "lua >= 5.4, < 5.5",
  "dkjson >= 2.5",
}
external_dependencies = {
  OPENBLAS = { library = "openblas" },
  LAPACKE = { header = "lapacke.h", library = "lapacke" },
  NLOPT = { header = "nlopt.h", library = "nlopt" },
  FFTW3 = { header = "fftw3.h", library = "fftw3" },
  SUNDIALS = { header = "cvode/cvode.h", library = "sundials_cvode" },
}
build = {
  type = "cmake",
  variables = {
    CMAKE_BUILD_TYPE = "Release",
    CMAKE_INSTALL_PREFIX = "$(PREFIX)",
    WG_BUILD_TESTS = "OFF",
    WG_INSTALL_LUADIR = "$(LUADIR)",
    WG_INSTALL_LUACDIR = "$(LIBDIR)",
  },
}
