# cormp-echo: MANEUVER and STATUS messages, readable, live or from a log.
find_library(LCM_LIBRARY lcm REQUIRED)
add_executable(cormp-echo echo.c)
target_link_libraries(cormp-echo PRIVATE cormp_lcm cormp_core ${LCM_LIBRARY} cormp_warnings)
install(TARGETS cormp-echo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
