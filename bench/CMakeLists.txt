find_package(benchmark CONFIG REQUIRED)
add_executable(atmolut_microbench microbench.cpp)
target_link_libraries(atmolut_microbench PRIVATE atmolut::atmolut atmolut::reference benchmark::benchmark atmolut_warnings)

# The shared GLSL's cost per pixel on the GL driver, against the seed paper's loops as a shader.
if(TARGET atmolut::gl)
  add_executable(atmolut_gl_bench gl_sky_pass.cpp)
  target_include_directories(atmolut_gl_bench PRIVATE ${PROJECT_SOURCE_DIR}/gl ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(atmolut_gl_bench PRIVATE atmolut::gl PkgConfig::EPOXY atmolut_warnings)
  include(${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
  atmolut_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/methods_glsl.h atmolut::bench methods_glsl_source
    ${PROJECT_SOURCE_DIR}/shaders/methods/atmolut_methods.glsl)
  target_include_directories(atmolut_gl_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endif()
