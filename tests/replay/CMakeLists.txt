add_executable(test_replay test_replay.c)
target_link_libraries(test_replay PRIVATE cormp_replay PkgConfig::CMOCKA cormp_warnings)
add_test(NAME replay COMMAND test_replay)
