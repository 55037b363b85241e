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
