# cormp-replay: the log player, driver detection, baselines and comparison,
# and its throughput benchmark.
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)

add_library(cormp_replay STATIC
  eventlog.c replay.c driver.c baselines.c compare.c output.c synth.c)
target_include_directories(cormp_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cormp_replay PUBLIC cormp_core cormp_lcm PkgConfig::LCM m PRIVATE cormp_warnings)

add_executable(cormp-replay main.c)
target_link_libraries(cormp-replay PRIVATE cormp_replay cormp_warnings)
# --config reads the same INI file as cormpd, with the daemon's own reader.
if(TARGET cormpd_lib)
  target_link_libraries(cormp-replay PRIVATE cormpd_lib)
  target_compile_definitions(cormp-replay PRIVATE CORMP_REPLAY_HAVE_CONFIG)
elseif(EXISTS ${PROJECT_SOURCE_DIR}/src/daemon/config.c)
  pkg_check_modules(INIH IMPORTED_TARGET inih)
  if(INIH_FOUND)
    target_sources(cormp-replay PRIVATE ${PROJECT_SOURCE_DIR}/src/daemon/config.c)
    target_include_directories(cormp-replay PRIVATE ${PROJECT_SOURCE_DIR}/src/daemon)
    target_link_libraries(cormp-replay PRIVATE PkgConfig::INIH)
    target_compile_definitions(cormp-replay PRIVATE CORMP_REPLAY_HAVE_CONFIG)
  endif()
endif()

add_executable(cormp-replay-bench bench.c)
target_link_libraries(cormp-replay-bench PRIVATE cormp_replay cormp_warnings)

install(TARGETS cormp-replay cormp-replay-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
