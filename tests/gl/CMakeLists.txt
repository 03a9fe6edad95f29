# Determinism variants of the gl module's differential tests: the same exact
# comparisons against the int64 statement of docs/arithmetic.md under other llvmpipe thread
# counts, an older instruction set, and EGL surfaceless. Every variant must match the reference
# bit for bit, so they all agree with each other.
if(TARGET ps1x_gl_test)
  set(_filter "--gtest_filter=Arith*:IntExactness*:FloatProfile*:Sampling*:Pass.*")
  set(_variants
    "lp_threads_1|LP_NUM_THREADS=1"
    "lp_threads_2|LP_NUM_THREADS=2"
    "cpu_caps_sse41|GALLIUM_OVERRIDE_CPU_CAPS=sse4.1"
    "egl_surfaceless|PS1X_TEST_BACKEND=egl")
  foreach(v ${_variants})
    string(REPLACE "|" ";" _parts "${v}")
    list(GET _parts 0 _name)
    list(GET _parts 1 _env)
    add_test(NAME gl.determinism.${_name} COMMAND ps1x_gl_test ${_filter})
    set_tests_properties(gl.determinism.${_name} PROPERTIES
      ENVIRONMENT "${_env};PS1X_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS "gl;determinism")
  endforeach()
endif()

# The same determinism variants for the engines: multipass and fused against the
# reference on random valid programs and the staging chain, under each variant; the full
# fixture sweep runs once in the plain `engine.` tests (each variant recompiles every program,
# a CPU-caps variant defeats Mesa's shader cache). GlEngines.OsMesaAndEgl_IdenticalBytes (in
# the plain run) compares OSMesa with EGL surfaceless byte for byte.
if(TARGET ps1x_engine_test)
  set(_engine_filter "--gtest_filter=GlEngines.Random*:Staging.*")
  foreach(v ${_variants})
    string(REPLACE "|" ";" _parts "${v}")
    list(GET _parts 0 _name)
    list(GET _parts 1 _env)
    add_test(NAME engine.determinism.${_name} COMMAND ps1x_engine_test ${_engine_filter})
    set_tests_properties(engine.determinism.${_name} PROPERTIES
      ENVIRONMENT "${_env};PS1X_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS "gl;determinism")
  endforeach()
endif()
