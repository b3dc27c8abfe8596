# atmolut_embed_text(HEADER NAMESPACE FUNCTION FILE): writes HEADER, which defines
# `inline const char* NAMESPACE::FUNCTION()` returning FILE's text, at configure time; CMake
# configures again when FILE changes. For GLSL the apps compile at run time and their tests
# compile as C++ (one source).
function(atmolut_embed_text header namespace function file)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} text)
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR} ${file})
  file(CONFIGURE OUTPUT ${header} CONTENT
"// Generated from ${name} by cmake/embed_text.cmake; do not edit.
#pragma once
namespace ${namespace} {
inline const char* ${function}() {
  return R\"atmotext(@text@)atmotext\";
}
}  // namespace ${namespace}
" @ONLY)
endfunction()
