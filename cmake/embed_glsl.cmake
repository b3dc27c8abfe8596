# Writes OUT, a C++ file defining atmolut::shader_sources() with the text of each GLSL file of
# FILES (a ;-list of paths, in order) as a raw string literal. Run with cmake -P.
set(body "")
foreach(path IN LISTS FILES)
  file(READ "${path}" text)
  get_filename_component(name "${path}" NAME)
  string(APPEND body "      {\"${name}\", R\"atmoglsl(${text})atmoglsl\"},\n")
endforeach()
file(WRITE "${OUT}.tmp" "// Generated from shaders/atmolut/*.glsl by cmake/embed_glsl.cmake; do not edit.
#include \"atmolut/shader_data.h\"

namespace atmolut {
const std::vector<ShaderSource>& shader_sources() {
  static const std::vector<ShaderSource> sources = {
${body}  };
  return sources;
}
}  // namespace atmolut
")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
