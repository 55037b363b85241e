# The LCM adapter: raw message bytes in, world snapshot out, MANEUVER and
# STATUS bytes out. No LCM handle and no heap, so the daemon, the log player
# and the simulator bridges share it.
add_library(cormp_lcm STATIC adapter.c)
target_include_directories(cormp_lcm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(cormp_lcm PUBLIC cormp_lcmtypes cormp_core PRIVATE cormp_warnings m)
set_target_properties(cormp_lcm PROPERTIES POSITION_INDEPENDENT_CODE ON)
