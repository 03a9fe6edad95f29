# GL plumbing: contexts, float textures and FBOs, program cache, pass runner.

# --- glad 2 loader, generated at build time from the specs shipped with python3-glad --------
# --mx: the function table is a struct owned by each context object (no global GL state,
# CONTRIBUTING.md style rule 2); every entry point is loaded from the active backend
# (docs/design.md pitfall 1).
set(PS1X_GLAD_PYTHON /usr/bin/python3 CACHE FILEPATH "Python that has the glad 2 package")
set(PS1X_GLAD /usr/bin/glad CACHE FILEPATH "glad 2 generator script")
set(_glad_out ${PROJECT_BINARY_DIR}/generated/glad2)
set(_glad_extensions
  GL_ARB_texture_float GL_ARB_framebuffer_object GL_EXT_framebuffer_object
  GL_ARB_color_buffer_float GL_ARB_draw_buffers GL_ATI_fragment_shader
  GL_EXT_gpu_shader4 GL_ARB_shader_bit_encoding)
string(REPLACE ";" "," _glad_ext_arg "${_glad_extensions}")
add_custom_command(
  OUTPUT ${_glad_out}/include/glad/gl.h ${_glad_out}/src/gl.c
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_glad_out}
  COMMAND ${PS1X_GLAD_PYTHON} ${PS1X_GLAD} --quiet --reproducible --api gl:compatibility=2.1
          --extensions ${_glad_ext_arg} --out-path ${_glad_out} c --mx
  COMMENT "glad 2: generating the GL 2.1 compatibility loader"
  VERBATIM)

# --- glsl/ embedded into a header -----------------------------------------------------------
file(GLOB _glsl_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/glsl/*.glsl
  ${PROJECT_SOURCE_DIR}/glsl/*.vert ${PROJECT_SOURCE_DIR}/glsl/*.frag)
set(_glsl_header ${PROJECT_BINARY_DIR}/generated/ps1x_glsl/embedded.h)
add_custom_command(
  OUTPUT ${_glsl_header}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_glsl_header} "-DFILES=${_glsl_files}"
          -DROOT=${PROJECT_SOURCE_DIR}/glsl -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_glsl.cmake
  DEPENDS ${_glsl_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_glsl.cmake
  COMMENT "Embedding glsl/ helpers"
  VERBATIM)
add_custom_target(ps1x_gl_generated DEPENDS ${_glad_out}/include/glad/gl.h ${_glsl_header})

set(_gl_deps ps1x_common ps1x_profile fmt::fmt glm::glm PkgConfig::OSMESA PkgConfig::EGL
  ${CMAKE_DL_LIBS})
# The reference interpreter is the peer the helpers' differential tests also compare against.
if(TARGET ps1x_reference)
  list(APPEND _gl_deps ps1x_reference)
endif()
ps1x_module(gl ${_gl_deps})
if(TARGET ps1x_reference)
  target_compile_definitions(ps1x_gl PUBLIC PS1X_GL_HAS_REFERENCE=1)
endif()
target_sources(ps1x_gl PRIVATE ${_glad_out}/src/gl.c)
set_source_files_properties(${_glad_out}/src/gl.c PROPERTIES COMPILE_OPTIONS "-w")
target_include_directories(ps1x_gl PUBLIC ${_glad_out}/include)
add_dependencies(ps1x_gl ps1x_gl_generated)
