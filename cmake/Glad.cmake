# Generates the GL 4.5 core + EGL 1.5 loader with glad 2 at build time (nothing generated is committed).
set(OQ_GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
set(OQ_GLAD_SOURCES ${OQ_GLAD_DIR}/src/gl.c ${OQ_GLAD_DIR}/src/egl.c)
set(OQ_GL_EXTENSIONS
  GL_KHR_debug GL_ARB_timer_query
  EGL_MESA_platform_surfaceless EGL_EXT_platform_base EGL_EXT_platform_device
  EGL_EXT_device_base EGL_EXT_device_enumeration EGL_EXT_device_query EGL_EXT_device_drm
  EGL_KHR_surfaceless_context EGL_KHR_create_context EGL_KHR_no_config_context)
list(JOIN OQ_GL_EXTENSIONS "," OQ_GL_EXTENSIONS_CSV)
add_custom_command(
  OUTPUT ${OQ_GLAD_SOURCES} ${OQ_GLAD_DIR}/include/glad/gl.h ${OQ_GLAD_DIR}/include/glad/egl.h
  COMMAND ${GLAD_EXECUTABLE} --quiet --reproducible --api "gl:core=4.5,egl=1.5"
          --extensions "${OQ_GL_EXTENSIONS_CSV}" --out-path ${OQ_GLAD_DIR} c
  COMMENT "Generating the GL/EGL loader with glad 2"
  VERBATIM)
add_library(oq_glad STATIC ${OQ_GLAD_SOURCES})
target_include_directories(oq_glad SYSTEM PUBLIC ${OQ_GLAD_DIR}/include)
target_link_libraries(oq_glad PUBLIC ${CMAKE_DL_LIBS})
set_target_properties(oq_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)
