# Test fixtures shared with tests/daemon: valid messages of a simple scene.
add_library(cormp_testmsg STATIC testmsg.c)
target_include_directories(cormp_testmsg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cormp_testmsg PUBLIC cormp_lcmtypes PRIVATE cormp_warnings)

add_executable(test_lcm_adapter test_adapter.c)
target_link_libraries(test_lcm_adapter PRIVATE cormp_lcm cormp_core cormp_testmsg PkgConfig::CMOCKA cormp_warnings m)
add_test(NAME lcm_adapter COMMAND test_lcm_adapter)

find_library(LCM_LIBRARY lcm REQUIRED)
add_executable(test_lcm_echo test_echo.c)
target_link_libraries(test_lcm_echo PRIVATE cormp_lcm cormp_testmsg PkgConfig::CMOCKA ${LCM_LIBRARY} cormp_warnings)
add_test(NAME lcm_echo COMMAND test_lcm_echo $<TARGET_FILE:cormp-echo>)
