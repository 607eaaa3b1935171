# libFuzzer harnesses for every reader of the engine (docs/reliability.md). Configured by
# -DWG_FUZZ=ON in a build folder of its own, with clang and the sanitizers:
#   CC=clang cmake -S . -B build-fuzz -DWG_FUZZ=ON -DWG_SANITIZE=ON -DWG_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target wg_fuzz
# The engine (wagner_objects, the objects of wagner_core; wagner_bind) gets -fsanitize=fuzzer-no-link on top of the
# AddressSanitizer + UBSan flags of WG_SANITIZE; each harness links -fsanitize=fuzzer.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WG_FUZZ needs clang (libFuzzer): configure with CC=clang, got ${CMAKE_C_COMPILER_ID}")
endif()
if(NOT WG_SANITIZE)
  message(FATAL_ERROR "WG_FUZZ runs the harnesses under ASan + UBSan: add -DWG_SANITIZE=ON")
endif()

set(WG_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# clang_compat.h: the CMPLX that glibc gives GCC only
set(WG_FUZZ_COMPAT -include "${CMAKE_CURRENT_SOURCE_DIR}/clang_compat.h")
target_compile_options(wagner_objects PRIVATE -fsanitize=fuzzer-no-link ${WG_FUZZ_COMPAT}) # the objects of libwagner.a
target_compile_options(wagner_bind PRIVATE -fsanitize=fuzzer-no-link ${WG_FUZZ_COMPAT})

add_library(wg_fuzz_common STATIC fuzz_common.c)
target_compile_options(wg_fuzz_common PRIVATE ${WG_FUZZ_FLAGS} -fsanitize=fuzzer-no-link -Werror)

add_custom_target(wg_fuzz)

# wg_fuzz_harness(<name> <source> [LUA <reader>]): the executable fuzz_<name>
function(wg_fuzz_harness name src)
  cmake_parse_arguments(H "" "LUA" "" ${ARGN})
  set(t fuzz_${name})
  if(H_LUA)
    add_executable(${t} ${src} $<TARGET_OBJECTS:wagner_bind>)
    target_include_directories(${t} PRIVATE ${WG_LUA_INCLUDE_DIR})
    target_compile_definitions(${t} PRIVATE WG_FUZZ_READER="${H_LUA}"
      WG_FUZZ_LUA_DIR="${CMAKE_SOURCE_DIR}/lua" WG_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(${t} PRIVATE wg_fuzz_common wagner_core ${WG_LUA_LIBRARY} dl)
  else()
    add_executable(${t} ${src})
    target_link_libraries(${t} PRIVATE wg_fuzz_common wagner_core)
  endif()
  target_compile_options(${t} PRIVATE ${WG_FUZZ_FLAGS} -fsanitize=fuzzer -Werror)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(wg_fuzz ${t})
endfunction()

# the C readers, called directly
wg_fuzz_harness(op4 fuzz_op4.c)
wg_fuzz_harness(csv fuzz_csv.c)
# the readers reached from Lua (readers.lua)
foreach(r op4_lua csv_lua branch_json branch_csv rbf rom_json rom_csv data)
  wg_fuzz_harness(${r} fuzz_lua.c LUA ${r})
endforeach()
