# atmolut::gl: the shared GLSL on OpenGL 4.1 core, headless through EGL (llvmpipe without a GPU).
# Optional: without epoxy or EGL the rest of atmolut builds and `query --method glsl` says so.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(EPOXY QUIET IMPORTED_TARGET GLOBAL epoxy)
endif()
find_package(OpenGL QUIET COMPONENTS EGL GLOBAL)
if(NOT EPOXY_FOUND OR NOT OpenGL_EGL_FOUND)
  message(STATUS "atmolut: epoxy or EGL not found (scripts/setup.sh installs them): atmolut::gl is not built")
  return()
endif()

add_library(atmolut_gl context.cpp program.cpp atmosphere.cpp render_target.cpp ray_evaluator.cpp)
add_library(atmolut::gl ALIAS atmolut_gl)
# Epoxy resolves GL and EGL entry points at run time; linking libEGL keeps EGL a hard dependency.
target_link_libraries(atmolut_gl PUBLIC atmolut PRIVATE PkgConfig::EPOXY OpenGL::EGL
  $<BUILD_INTERFACE:atmolut_warnings>)
set_target_properties(atmolut_gl PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME gl)
install(TARGETS atmolut_gl EXPORT atmolutTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(ATMOLUT_HAVE_GL ON PARENT_SCOPE)  # for atmolutConfig.cmake: find epoxy and EGL again
