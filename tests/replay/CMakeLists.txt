add_executable(test_replay test_replay.c)
target_link_libraries(test_replay PRIVATE cormp_replay PkgConfig::CMOCKA cormp_warnings)
add_test(NAME replay COMMAND test_replay)

# cormp-replay-bench refuses a number it cannot read whole (atof read "abc" as 0)
add_test(NAME replay_bench_bad_args COMMAND cormp-replay-bench --minutes abc)
set_tests_properties(replay_bench_bad_args PROPERTIES PASS_REGULAR_EXPRESSION "cormp-replay-bench: bad arguments")
