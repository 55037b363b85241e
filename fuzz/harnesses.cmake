# The fuzz harnesses, shared by fuzz/CMakeLists.txt (libFuzzer builds, clang)
# and tests/gates/CMakeLists.txt (the same harnesses with a standalone main
# that replays the committed corpora as regression tests, any compiler).
#
# cormp_fuzz_harnesses(<suffix> <extra sources> <extra link options>) defines
# one executable per harness, named fuzz_<harness><suffix>, and sets
# CORMP_FUZZ_HARNESSES in the caller's scope to the harness names.
set(CORMP_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})

function(cormp_fuzz_harnesses suffix extra_src link_opts)
  set(common ${CORMP_FUZZ_DIR}/harness.c ${CORMP_FUZZ_DIR}/msgs.c ${extra_src})
  set(names "")
  set(channels ego objects road signals route command)
  set(i 0)
  foreach(ch ${channels})
    set(t fuzz_adapter_${ch}${suffix})
    add_executable(${t} ${CORMP_FUZZ_DIR}/fuzz_adapter.c ${common})
    target_compile_definitions(${t} PRIVATE FUZZ_CHANNEL=${i})
    list(APPEND names adapter_${ch})
    math(EXPR i "${i} + 1")
  endforeach()
  add_executable(fuzz_outputs${suffix} ${CORMP_FUZZ_DIR}/fuzz_outputs.c ${common})
  add_executable(fuzz_pipeline${suffix} ${CORMP_FUZZ_DIR}/fuzz_pipeline.c ${common})
  # The config reader and the event log reader are compiled into their
  # harnesses (config.c is part of cormpd_lib, which also pulls in LCM;
  # eventlog.c of the replay library).
  add_executable(fuzz_config${suffix} ${CORMP_FUZZ_DIR}/fuzz_config.c ${common}
                 ${PROJECT_SOURCE_DIR}/src/daemon/config.c)
  target_include_directories(fuzz_config${suffix} PRIVATE ${PROJECT_SOURCE_DIR}/src/daemon)
  target_link_libraries(fuzz_config${suffix} PRIVATE PkgConfig::CORMP_FUZZ_INIH)
  add_executable(fuzz_eventlog${suffix} ${CORMP_FUZZ_DIR}/fuzz_eventlog.c ${common}
                 ${PROJECT_SOURCE_DIR}/tools/replay/eventlog.c)
  target_include_directories(fuzz_eventlog${suffix} PRIVATE ${PROJECT_SOURCE_DIR}/tools/replay)
  list(APPEND names outputs pipeline config eventlog)
  foreach(h ${names})
    target_include_directories(fuzz_${h}${suffix} PRIVATE ${CORMP_FUZZ_DIR})
    target_link_libraries(fuzz_${h}${suffix} PRIVATE cormp_lcm cormp_core cormp_lcmtypes cormp_warnings m)
    if(link_opts)
      target_link_options(fuzz_${h}${suffix} PRIVATE ${link_opts})
    endif()
  endforeach()
  set(CORMP_FUZZ_HARNESSES ${names} PARENT_SCOPE)
endfunction()

if(NOT TARGET PkgConfig::CORMP_FUZZ_INIH)
  pkg_check_modules(CORMP_FUZZ_INIH REQUIRED IMPORTED_TARGET inih)
endif()
