# cormpd: the planner daemon. The daemon code is a library so that the
# tests and the benchmark drive the same cycle function in-process.
find_library(LCM_LIBRARY lcm REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

add_library(cormpd_lib STATIC config.c daemon.c)
target_include_directories(cormpd_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cormpd_lib PUBLIC cormp_lcm cormp_core ${LCM_LIBRARY} PkgConfig::INIH m
                      PRIVATE cormp_warnings)

add_executable(cormpd main.c)
target_link_libraries(cormpd PRIVATE cormpd_lib cormp_warnings)

install(TARGETS cormpd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/config/cormpd.ini DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/cormp)
configure_file(${PROJECT_SOURCE_DIR}/config/cormpd.service.in ${CMAKE_CURRENT_BINARY_DIR}/cormpd.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cormpd.service DESTINATION lib/systemd/system)

# cormpd-bench: the real daemon over udpm with a 20 Hz publisher; prints
# tick-to-received latency, perception age, tick jitter and RSS.
add_executable(cormpd-bench bench.c)
target_link_libraries(cormpd-bench PRIVATE cormp_lcm cormp_core ${LCM_LIBRARY} cormp_warnings)
add_dependencies(cormpd-bench cormpd)
# Not installed: a measuring harness that starts the daemon under test (fork + execvp,
# fixed argv, no shell); the installed programs start no other program.
