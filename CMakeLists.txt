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
add_library(wagner_core STATIC ${WG_CORE_SOURCES})
set_target_properties(wagner_core PROPERTIES OUTPUT_NAME wagner)
target_include_directories(wagner_core PUBLIC
  "${CMAKE_SOURCE_DIR}/engine/include"
  ${WG_CBLAS_INCLUDE_DIR} ${WG_LAPACKE_INCLUDE_DIR} ${WG_NLOPT_INCLUDE_DIR} ${WG_FFTW_INCLUDE_DIR})
target_link_libraries(wagner_core PUBLIC ${WG_LAPACKE_LIBRARY} ${WG_OPENBLAS_LIBRARY}
  ${WG_NLOPT_LIBRARY} ${WG_FFTW_LIBRARY} m)
if(WG_WITH_SUNDIALS)
  target_include_directories(wagner_core PUBLIC ${WG_SUNDIALS_INCLUDE_DIR})
  target_link_libraries(wagner_core PUBLIC ${WG_SUNDIALS_LIBRARIES})
  target_compile_definitions(wagner_core PUBLIC WG_HAVE_SUNDIALS=1)
endif()
target_compile_definitions(wagner_core PUBLIC WG_VERSION="${PROJECT_VERSION}")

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
target_compile_definitions(wagner PRIVATE ${WG_LINEEDIT_DEFINE}
  WG_LUA_SRC_DIR="${WG_LUA_SRC_DIR}"
  WG_LUA_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/share/wagner/lua")
set_target_properties(wagner PROPERTIES ENABLE_EXPORTS ON)

install(TARGETS wagner_core ARCHIVE DESTINATION lib)
install(DIRECTORY engine/include/wagner DESTINATION include)
install(TARGETS wagner RUNTIME DESTINATION bin)
install(TARGETS wagner_lua LIBRARY DESTINATION lib/lua/5.4/wagner)
install(DIRECTORY lua/wagner DESTINATION share/wagner/lua)

# Benchmarks' C baselines (scripts/bench/*.c), built beside the engine.
add_subdirectory(scripts/bench)

if(WG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
