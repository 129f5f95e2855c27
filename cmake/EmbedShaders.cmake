# Embeds every renderer/shaders/*.glsl and reference/gl_kernels/*.glsl into a generated C++ source
# at build time (names are file names, unique over both folders).
# Access: #include "oq_shaders.hpp"  ->  std::string_view oqbench::shader_source("name.glsl")
file(GLOB OQ_SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/renderer/shaders/*.glsl
     ${CMAKE_SOURCE_DIR}/reference/gl_kernels/*.glsl)
set(OQ_SHADER_CPP ${CMAKE_BINARY_DIR}/generated/oq_shaders.cpp)
add_custom_command(
  OUTPUT ${OQ_SHADER_CPP} ${CMAKE_BINARY_DIR}/generated/oq_shaders.hpp
  COMMAND ${CMAKE_COMMAND} -DOUT_DIR=${CMAKE_BINARY_DIR}/generated "-DFILES=${OQ_SHADER_FILES}"
          -P ${CMAKE_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
  DEPENDS ${OQ_SHADER_FILES} ${CMAKE_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)
add_library(oq_shaders STATIC ${OQ_SHADER_CPP})
target_include_directories(oq_shaders PUBLIC ${CMAKE_BINARY_DIR}/generated)
