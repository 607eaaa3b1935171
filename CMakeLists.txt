cmake_minimum_required(VERSION 3.25)
project(wagner VERSION 0.1.0 LANGUAGES C)

option(WG_WITH_SUNDIALS "Find and link SUNDIALS (CVODE)" ON)
option(WG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WG_BUILD_TESTS "Build the test suite" ON)
option(WG_WERROR "Treat compiler warnings as errors (the test builds use it)" OFF)
option(WG_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang, with WG_SANITIZE)" OFF)
set(WG_LINEEDIT "libedit" CACHE STRING "REPL line editing: libedit, readline or none")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/engine/cmake")
include(WagnerDeps)

add_compile_options(-Wall -Wextra -Wpedantic)
if(WG_WERROR)
  add_compile_options(-Werror)
endif()
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(WG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(WG_LUA_SRC_DIR "${CMAKE_SOURCE_DIR}/lua")
set(WG_MODULE_DIR "${CMAKE_BINARY_DIR}/lua")

# ---- libwagner: the numerics, no Lua anywhere ----------------------------------------------
file(GLOB WG_CORE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_SOURCE_DIR}/engine/core/*.c"
     "${CMAKE_SOURCE_DIR}/engine/la/*.c"
     "${CMAKE_SOURCE_DIR}/engine/model/*.c"
     "${CMAKE_SOURCE_DIR}/engine/aero/*.c"
     "${CMAKE_SOURCE_DIR}/engine/flutter/*.c"
     "${CMAKE_SOURCE_DIR}/engine/ode/*.c"
     "${CMAKE_SOURCE_DIR}/engine/nl/*.c"
     "${CMAKE_SOURCE_DIR}/engine/cont/*.c"
     "${CMAKE_SOURCE_DIR}/engine/nform/*.c"
     "${CMAKE_SOURCE_DIR}/engine/rom/*.c"
     "${CMAKE_SOURCE_DIR}/engine/io/*.c")
# Compiled once (position-independent), archived as libwagner.a and linked as libwagner.so;
# wagner_usage carries the include folders, definitions and libraries both need.
add_library(wagner_usage INTERFACE)
target_include_directories(wagner_usage INTERFACE
  "${CMAKE_SOURCE_DIR}/engine/include"
  ${WG_CBLAS_INCLUDE_DIR} ${WG_LAPACKE_INCLUDE_DIR} ${WG_NLOPT_INCLUDE_DIR} ${WG_FFTW_INCLUDE_DIR})
target_link_libraries(wagner_usage INTERFACE ${WG_LAPACKE_LIBRARY} ${WG_OPENBLAS_LIBRARY}
  ${WG_NLOPT_LIBRARY} ${WG_FFTW_LIBRARY} m)
if(WG_WITH_SUNDIALS)
  target_include_directories(wagner_usage INTERFACE ${WG_SUNDIALS_INCLUDE_DIR})
  target_link_libraries(wagner_usage INTERFACE ${WG_SUNDIALS_LIBRARIES})
  target_compile_definitions(wagner_usage INTERFACE WG_HAVE_SUNDIALS=1)
endif()
target_compile_definitions(wagner_usage INTERFACE WG_VERSION="${PROJECT_VERSION}")
add_library(wagner_objects OBJECT ${WG_CORE_SOURCES})
target_link_libraries(wagner_objects PUBLIC wagner_usage)
add_library(wagner_core STATIC $<TARGET_OBJECTS:wagner_objects>)
set_target_properties(wagner_core PROPERTIES OUTPUT_NAME wagner)
target_link_libraries(wagner_core PUBLIC wagner_usage)
add_library(wagner_shared SHARED $<TARGET_OBJECTS:wagner_objects>)
set_target_properties(wagner_shared PROPERTIES OUTPUT_NAME wagner VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(wagner_shared PUBLIC wagner_usage)

# ---- the Lua binding (objects shared by the module and the executable) ---------------------
file(GLOB WG_BIND_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/engine/bind/*.c")
add_library(wagner_bind OBJECT ${WG_BIND_SOURCES})
target_include_directories(wagner_bind PUBLIC "${CMAKE_SOURCE_DIR}/engine/bind" ${WG_LUA_INCLUDE_DIR})
target_link_libraries(wagner_bind PUBLIC wagner_core)

# (b) the module for the stock interpreter: require "wagner" finds lua/wagner/init.lua on
# package.path and this wagner/core.so on package.cpath. It links no liblua: the symbols
# come from the interpreter that loads it.
add_library(wagner_lua MODULE $<TARGET_OBJECTS:wagner_bind>)
target_link_libraries(wagner_lua PRIVATE wagner_core)
set_target_properties(wagner_lua PROPERTIES
  PREFIX "" OUTPUT_NAME core LIBRARY_OUTPUT_DIRECTORY "${WG_MODULE_DIR}/wagner")

# (c) the wagner executable: Lua 5.4 with the engine preloaded, scripts and the REPL.
file(GLOB WG_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/engine/app/*.c")
add_executable(wagner ${WG_APP_SOURCES} $<TARGET_OBJECTS:wagner_bind>)
target_include_directories(wagner PRIVATE "${CMAKE_SOURCE_DIR}/engine/bind"
  ${WG_LUA_INCLUDE_DIR} ${WG_LINEEDIT_INCLUDE_DIR})
target_link_libraries(wagner PRIVATE wagner_core ${WG_LUA_LIBRARY} ${WG_LINEEDIT_LIBRARY} dl)
# Install layout (cmake --install build [--prefix P]; docs/install.md): the Lua files and the C
# module in Lua 5.4's standard folders under the prefix (for /usr/local, the stock lua5.4 finds
# them with no LUA_PATH), models and docs under share/.
include(GNUInstallDirs)
set(WG_INSTALL_LUADIR "share/lua/5.4" CACHE STRING "Lua files, relative to the prefix (or absolute)")
set(WG_INSTALL_LUACDIR "lib/lua/5.4" CACHE STRING "the Lua C module, relative to the prefix (or absolute)")
target_compile_definitions(wagner PRIVATE ${WG_LINEEDIT_DEFINE}
  WG_LUA_SRC_DIR="${WG_LUA_SRC_DIR}"
  WG_LUA_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${WG_INSTALL_LUADIR}"
  WG_LUA_INSTALL_REL="${WG_INSTALL_LUADIR}")
set_target_properties(wagner PROPERTIES ENABLE_EXPORTS ON)

install(TARGETS wagner_core ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS wagner_shared LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine/include/wagner DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS wagner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS wagner_lua LIBRARY DESTINATION ${WG_INSTALL_LUACDIR}/wagner)
install(DIRECTORY lua/wagner DESTINATION ${WG_INSTALL_LUADIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wagner/models)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES docs/wagner.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
if(WG_WITH_SUNDIALS)
  set(WG_PC_SUNDIALS "-lsundials_cvode -lsundials_nvecserial -lsundials_sunlinsoldense -lsundials_sunmatrixdense")
endif()
# the prefix relative to the .pc file, so that the file stays right under cmake --install --prefix
file(RELATIVE_PATH WG_PC_UP "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" WG_PC_UP "${WG_PC_UP}")
configure_file(engine/cmake/wagner.pc.in wagner.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/wagner.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Benchmarks' C baselines (scripts/bench/*.c), built beside the engine.
add_subdirectory(scripts/bench)

if(WG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
