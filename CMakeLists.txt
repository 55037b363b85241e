cmake_minimum_required(VERSION 3.16)
project(cormp VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)

option(CORMP_BUILD_TESTS "Build the CMocka tests" ON)
option(CORMP_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CORMP_COVERAGE "Build with gcov instrumentation for coverage reports" OFF)
option(CORMP_FUZZ "Build the libFuzzer harnesses in fuzz/ (needs clang)" OFF)
option(CORMP_HARDEN "Stack protector, _FORTIFY_SOURCE, PIE, full RELRO" ON)

if(CORMP_HARDEN)
  include(CheckPIESupported)
  check_pie_supported()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fstack-protector-strong
    "$<$<NOT:$<CONFIG:Debug>>:-D_FORTIFY_SOURCE=2>")
  add_link_options(-Wl,-z,relro -Wl,-z,now)
endif()
# Link-time optimisation in the optimised builds: the core's phases call
# each other's small helpers across files (lane lookups, the RSS terms,
# the mu functions), which the compiler can then inline. Not with the
# sanitizers, coverage or the fuzzers (their own instrumented builds).
option(CORMP_LTO "Link-time optimisation for Release and RelWithDebInfo" ON)
if(CORMP_LTO AND NOT CORMP_SANITIZE AND NOT CORMP_COVERAGE AND NOT CORMP_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT cormp_ipo_ok OUTPUT cormp_ipo_msg LANGUAGES C)
  if(cormp_ipo_ok)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
  else()
    message(STATUS "cormp: no link-time optimisation (${cormp_ipo_msg})")
  endif()
endif()
if(CORMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CORMP_COVERAGE)
  add_compile_options(--coverage -O0)
  add_link_options(--coverage)
endif()

# Strict warnings, errors on project code only. Generated LCM code is compiled
# in its own target without this interface.
add_library(cormp_warnings INTERFACE)
target_compile_options(cormp_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wstrict-prototypes
  -Wmissing-prototypes -Wdouble-promotion -Wformat=2 -Werror)

add_subdirectory(src/core)
foreach(dir lcmtypes src/lcm src/daemon tools/replay tools/echo tools/sim bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(CORMP_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

if(CORMP_BUILD_TESTS)
  enable_testing()
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
  add_subdirectory(tests)
endif()

install(DIRECTORY include/cormp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
