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

if(CORMP_BUILD_TESTS)
  enable_testing()
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
  add_subdirectory(tests)
endif()

install(DIRECTORY include/cormp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
