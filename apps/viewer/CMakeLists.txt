# atmolut-viewer: headless for now (EGL surfaceless through atmolut::gl). Added by the top level
# where atmolut::gl is built.
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# pkg-config rather than OpenImageIOConfig.cmake (apps/CMakeLists.txt says why).
pkg_check_modules(VIEWER_OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# The scene, its screenshots and the window's display pass as a library too: the GL tests
# render through it.
add_library(atmolut_viewer_core STATIC scene_cpu.cpp scene_gl.cpp image_io.cpp benchmark.cpp display_gl.cpp)
target_include_directories(atmolut_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/gl ${PROJECT_SOURCE_DIR}/apps/common)
target_link_libraries(atmolut_viewer_core PUBLIC atmolut::gl atmolut::reference PRIVATE PkgConfig::EPOXY PkgConfig::VIEWER_OIIO
  atmolut_warnings)

# The window's GL-free parts (the camera, the panel's atmosphere edits, the bake worker): the
# unit tests take them without a window system.
add_library(atmolut_viewer_controls STATIC camera.cpp atmosphere_edits.cpp bake_worker.cpp)
target_include_directories(atmolut_viewer_controls PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atmolut_viewer_controls PUBLIC atmolut::atmolut Threads::Threads PRIVATE atmolut_warnings)

add_executable(atmolut_viewer main.cpp)
set_target_properties(atmolut_viewer PROPERTIES OUTPUT_NAME atmolut-viewer)
target_link_libraries(atmolut_viewer PRIVATE atmolut_viewer_core atmolut::exr CLI11::CLI11 atmolut_warnings)
install(TARGETS atmolut_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The display rule's GLSL (apps/common/display.glsl, which display.h compiles as C++) for the
# window's display pass, and the comparison methods' (shaders/methods/), as strings.
include(${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
atmolut_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/display_glsl.h atmolut::viewer display_glsl_source
  ${PROJECT_SOURCE_DIR}/apps/common/display.glsl)
atmolut_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/methods_glsl.h atmolut::viewer methods_glsl_source
  ${PROJECT_SOURCE_DIR}/shaders/methods/atmolut_methods.glsl)
target_include_directories(atmolut_viewer_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
