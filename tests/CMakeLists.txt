# ctest is the one entry point: C unit tests, busted specs (run by the stock lua5.4 interpreter,
# which exercises the module face, and by the wagner executable, which exercises the embedded
# face), and the regression suites of published numbers.

set(WG_TEST_LUA_PATH "${CMAKE_SOURCE_DIR}/lua/?.lua;${CMAKE_SOURCE_DIR}/lua/?/init.lua;${CMAKE_SOURCE_DIR}/tests/lua/?.lua;;")
set(WG_TEST_LUA_CPATH "${WG_MODULE_DIR}/?.so;;")
# Lua paths contain ';', which is CMake's list separator: escape it for the ENVIRONMENT list.
string(REPLACE ";" "\\;" WG_TEST_LUA_PATH_ESC "${WG_TEST_LUA_PATH}")
string(REPLACE ";" "\\;" WG_TEST_LUA_CPATH_ESC "${WG_TEST_LUA_CPATH}")
set(WG_TEST_ENV
  "LUA_PATH=${WG_TEST_LUA_PATH_ESC}"
  "LUA_CPATH=${WG_TEST_LUA_CPATH_ESC}"
  "WG_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  "WG_BUILD_DIR=${CMAKE_BINARY_DIR}"
  "WG_EXE=$<TARGET_FILE:wagner>"
  "HOME=${CMAKE_BINARY_DIR}/test-home"
  "OPENBLAS_NUM_THREADS=1")
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/test-home")

# ---- the build itself: a missing dependency is reported by its Debian package ----
# Configure the tree again with every header (then every library) search confined to an empty
# root, so the first dependency is not found; the message must name the package to install
# (CMake re-wraps the message, hence the flexible white space).
add_test(NAME build.missing_header
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR} -B ${CMAKE_BINARY_DIR}/missing-header
          -DCMAKE_FIND_ROOT_PATH=${CMAKE_BINARY_DIR}/empty-root
          -DCMAKE_FIND_ROOT_PATH_MODE_INCLUDE=ONLY -DWG_BUILD_TESTS=OFF)
set_tests_properties(build.missing_header PROPERTIES
  PASS_REGULAR_EXPRESSION "header <lua\\.h> not found\\.[ \n]+On Debian 12 install it with:[ \n]+apt-get[ \n]+install[ \n]+liblua5\\.4-dev")
add_test(NAME build.missing_library
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR} -B ${CMAKE_BINARY_DIR}/missing-library
          -DCMAKE_FIND_ROOT_PATH=${CMAKE_BINARY_DIR}/empty-root
          -DCMAKE_FIND_ROOT_PATH_MODE_LIBRARY=ONLY -DWG_BUILD_TESTS=OFF)
set_tests_properties(build.missing_library PROPERTIES
  PASS_REGULAR_EXPRESSION "library liblua5\\.4 not found\\.[ \n]+On Debian 12 install it with:[ \n]+apt-get[ \n]+install[ \n]+liblua5\\.4-dev")
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/empty-root")

# ---- the installed copy: cmake --install into a temporary prefix, then a C program built with
# pkg-config, the stock lua5.4 and the installed wagner use it (not under the sanitizers: a
# program built against an instrumented libwagner needs the sanitizer runtime) ----
if(NOT WG_SANITIZE)
  add_test(NAME build.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh
           ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(build.install PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "install: 1 passed, 0 failed")
endif()

# ---- C unit tests: tests/c/test_<name>.c, each its own executable ----
file(GLOB WG_C_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/c/test_*.c")
foreach(src ${WG_C_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/c")
  target_link_libraries(${name} PRIVATE wagner_core util)
  add_test(NAME c.${name} COMMAND ${name})
  set_tests_properties(c.${name} PROPERTIES ENVIRONMENT "${WG_TEST_ENV}" TIMEOUT 300)
endforeach()

# ---- busted specs: tests/lua/<name>_spec.lua ----
file(GLOB WG_SPECS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/lua/*_spec.lua")
foreach(spec ${WG_SPECS})
  get_filename_component(name ${spec} NAME_WE)
  string(REGEX REPLACE "_spec$" "" name ${name})
  if(NOT WG_SANITIZE)
    # The stock interpreter cannot load an ASan-instrumented module, so under the sanitizer
    # the specs run in the (instrumented) wagner executable only.
    add_test(NAME lua.${name} COMMAND ${WG_LUA_INTERP} ${WG_BUSTED} --output=plainTerminal ${spec})
    set_tests_properties(lua.${name} PROPERTIES ENVIRONMENT "${WG_TEST_ENV}" TIMEOUT 600
                         WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
  endif()
  add_test(NAME wagner.${name} COMMAND wagner ${WG_BUSTED} --output=plainTerminal ${spec})
  set_tests_properties(wagner.${name} PROPERTIES ENVIRONMENT "${WG_TEST_ENV}" TIMEOUT 600
                       WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
endforeach()

# ---- regression suites of published numbers: tests/regression/<name>.lua, run by wagner ----
file(GLOB WG_REGRESSION CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/regression/*_spec.lua")
foreach(spec ${WG_REGRESSION})
  get_filename_component(name ${spec} NAME_WE)
  string(REGEX REPLACE "_spec$" "" name ${name})
  add_test(NAME regression.${name} COMMAND wagner ${WG_BUSTED} --output=plainTerminal ${spec})
  set_tests_properties(regression.${name} PROPERTIES ENVIRONMENT "${WG_TEST_ENV}" TIMEOUT 1200
                       WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
endforeach()

# test_noalloc counts the allocations of the hot paths by wrapping the allocator at link time
if(TARGET test_noalloc)
  target_link_options(test_noalloc PRIVATE "-Wl,--wrap=malloc" "-Wl,--wrap=calloc"
                      "-Wl,--wrap=realloc")
endif()
