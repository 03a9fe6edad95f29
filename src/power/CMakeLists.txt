# The article's technique (docs/technique.md): fit, modifier chains, max n, quantization-aware
# constants, translate texture, shader generator. Numerics only, no GL.
ps1x_module(power ps1x_common ps1x_asm ps1x_profile fmt::fmt)
# PrefetchFits spreads distinct fits over the cores.
find_package(Threads REQUIRED)
target_link_libraries(ps1x_power PUBLIC Threads::Threads)
# The tests parse and validate every generated shader and run the plain one on the reference
# interpreter (shader_gen_test.cpp); those checks switch on as the modules appear.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/asm/parser.cpp)
  target_compile_definitions(ps1x_power PUBLIC PS1X_POWER_HAVE_PARSER=1)
endif()
if(TARGET ps1x_validate AND EXISTS ${PROJECT_SOURCE_DIR}/src/validate/validate.cpp)
  target_link_libraries(ps1x_power PUBLIC ps1x_validate)
  target_compile_definitions(ps1x_power PUBLIC PS1X_POWER_HAVE_VALIDATOR=1)
endif()
if(TARGET ps1x_reference AND EXISTS ${PROJECT_SOURCE_DIR}/src/reference/interpreter.cpp)
  target_link_libraries(ps1x_power PUBLIC ps1x_reference)
  target_compile_definitions(ps1x_power PUBLIC PS1X_POWER_HAVE_REFERENCE=1)
endif()
