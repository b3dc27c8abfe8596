# Joins "#version 410 core", the shared GLSL files in order and an empty main into one fragment
# shader and has glslangValidator compile it. A missing file skips the test (CTest reads the
# "atmolut-glsl-skip:" line) so that the list may name files before they are written.
set(source "#version 410 core\n")
foreach(file IN LISTS FILES)
  if(NOT EXISTS ${SHADER_DIR}/${file})
    message("atmolut-glsl-skip: ${SHADER_DIR}/${file} does not exist yet")
    return()
  endif()
  file(READ ${SHADER_DIR}/${file} text)
  string(APPEND source "// ---- ${file}\n${text}\n")
endforeach()
string(APPEND source "void main() {}\n")
file(WRITE ${OUT} "${source}")
execute_process(COMMAND ${VALIDATOR} -S frag ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "glslangValidator rejects ${OUT}:\n${out}${err}")
endif()
message("glslangValidator accepts ${OUT}")
