# The planner core: no LCM, no clock, no heap after init.
add_library(cormp_core STATIC
  params.c
  names.c
  validate.c
  recognition.c
  identification.c
  evaluation.c
  decision.c
  step.c)
target_include_directories(cormp_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(cormp_core PUBLIC m PRIVATE cormp_warnings)
set_target_properties(cormp_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The core never reads errno: without it sqrt() is the instruction alone,
# with no call into libm for a negative argument (the results are the same,
# a NaN either way; only errno is not set). Its loops run over a few dozen
# samples or objects: unrolled, their counters and branches cost less (the
# same operations in the same order, so the same results).
target_compile_options(cormp_core PRIVATE -fno-math-errno -funroll-loops)
# The path table is computed two points at a time with SSE2 where the target
# has it; OFF builds the portable pair of scalars (the same bits: a build
# with it OFF replays the same bytes).
option(CORMP_SIMD "SSE2 for the path table where the target has it" ON)
if(NOT CORMP_SIMD)
  target_compile_definitions(cormp_core PRIVATE CORMP_NO_SIMD)
endif()
