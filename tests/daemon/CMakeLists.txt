# cormpd tests: configuration, in-process over memq://, no heap in the
find_package(Threads REQUIRED)
# cycle, and end to end with the real binary over udpm (LABELS udpm: these
# need a multicast route, see tools/test.sh).
add_executable(test_daemon_config test_config.c)
target_link_libraries(test_daemon_config PRIVATE cormpd_lib PkgConfig::CMOCKA cormp_warnings)
add_test(NAME daemon_config COMMAND test_daemon_config ${PROJECT_SOURCE_DIR}/config/cormpd.ini)

add_executable(test_daemon_memq test_memq.c)
target_link_libraries(test_daemon_memq PRIVATE cormpd_lib cormp_testmsg PkgConfig::CMOCKA cormp_warnings m)
add_test(NAME daemon_memq COMMAND test_daemon_memq)
add_test(NAME daemon_inproc_udpm COMMAND test_daemon_memq "udpm://239.255.76.67:7811?ttl=0")
set_tests_properties(daemon_inproc_udpm PROPERTIES LABELS udpm TIMEOUT 60)

# malloc is interposed here, which AddressSanitizer does too.
if(NOT CORMP_SANITIZE)
  add_executable(test_daemon_alloc test_alloc.c)
  target_link_libraries(test_daemon_alloc PRIVATE cormpd_lib cormp_testmsg PkgConfig::CMOCKA Threads::Threads
                        cormp_warnings m)
  target_link_options(test_daemon_alloc PRIVATE -Wl,--wrap=lcm_handle -Wl,--wrap=lcm_publish)
  add_test(NAME daemon_alloc COMMAND test_daemon_alloc)
  add_test(NAME daemon_alloc_udpm COMMAND test_daemon_alloc "udpm://239.255.76.67:7812?ttl=0")
  set_tests_properties(daemon_alloc_udpm PROPERTIES LABELS udpm TIMEOUT 60)
endif()

# End to end with the real binary over udpm; a test-specific port, ttl=0.
add_executable(test_daemon_e2e test_e2e.c)
target_link_libraries(test_daemon_e2e PRIVATE cormp_lcm cormp_testmsg PkgConfig::CMOCKA ${LCM_LIBRARY}
                      cormp_warnings)
# recv_buf_size: the default kernel buffer (208 KiB) overflows under the burst.
add_test(NAME daemon_e2e_udpm COMMAND test_daemon_e2e $<TARGET_FILE:cormpd>
         "udpm://239.255.76.67:7813?ttl=0&recv_buf_size=4194304")
set_tests_properties(daemon_e2e_udpm PROPERTIES LABELS udpm TIMEOUT 90)

# cormpd-bench refuses a number it cannot read whole, before starting anything
add_test(NAME daemon_bench_bad_args COMMAND cormpd-bench --seconds 5x)
set_tests_properties(daemon_bench_bad_args PROPERTIES PASS_REGULAR_EXPRESSION "--seconds '5x' is not an integer in 1..600")
add_test(NAME daemon_bench_bad_rate COMMAND cormpd-bench --rates 10,abc --seconds 1)
set_tests_properties(daemon_bench_bad_rate PROPERTIES PASS_REGULAR_EXPRESSION "rate 'abc' is not a number in \\[1, 50\\]")
