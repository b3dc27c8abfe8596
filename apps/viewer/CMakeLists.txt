# atmolut-viewer: headless for now (EGL surfaceless through atmolut::gl). Added by the top level
# where atmolut::gl is built.
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# pkg-config rather than OpenImageIOConfig.cmake (apps/CMakeLists.txt says why).
pkg_check_modules(VIEWER_OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# The scene and its screenshots as a library too: the GL tests render through it.
add_library(atmolut_viewer_core STATIC scene_cpu.cpp scene_gl.cpp image_io.cpp)
target_include_directories(atmolut_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/gl ${PROJECT_SOURCE_DIR}/apps/common)
target_link_libraries(atmolut_viewer_core PUBLIC atmolut::gl PRIVATE PkgConfig::EPOXY PkgConfig::VIEWER_OIIO
  atmolut_warnings)

add_executable(atmolut_viewer main.cpp)
set_target_properties(atmolut_viewer PROPERTIES OUTPUT_NAME atmolut-viewer)
target_link_libraries(atmolut_viewer PRIVATE atmolut_viewer_core atmolut::exr CLI11::CLI11 atmolut_warnings)
install(TARGETS atmolut_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The display rule's GLSL (apps/common/display.glsl, which display.h compiles as C++) as a string
# for the window's display pass: one source for the window and the written PNGs.
set(ATMOLUT_DISPLAY_GLSL ${PROJECT_SOURCE_DIR}/apps/common/display.glsl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ATMOLUT_DISPLAY_GLSL})
file(READ ${ATMOLUT_DISPLAY_GLSL} ATMOLUT_DISPLAY_GLSL_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/display_glsl.h CONTENT
"// Generated from apps/common/display.glsl by apps/viewer/CMakeLists.txt; do not edit.
#pragma once
namespace atmolut::viewer {
inline const char* display_glsl_source() {
  return R\"atmoglsl(@ATMOLUT_DISPLAY_GLSL_TEXT@)atmoglsl\";
}
}  // namespace atmolut::viewer
" @ONLY)
target_include_directories(atmolut_viewer_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
