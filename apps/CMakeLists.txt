find_package(CLI11 CONFIG REQUIRED)
# Debian's OpenImageIOConfig.cmake points at OpenCV headers and OIIO tools that its -dev package
# does not pull in; its pkg-config file has no such references.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# The query logic as a library too, so tests can check its messages without a process.
add_library(atmolut_cli STATIC atmolut/bake.cpp atmolut/query.cpp atmolut/render.cpp atmolut/render_view.cpp
  atmolut/bench.cpp atmolut/bench_sweep.cpp atmolut/bench_report.cpp atmolut/compare.cpp common/image_write.cpp)
target_include_directories(atmolut_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/atmolut ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(atmolut_cli PUBLIC atmolut::atmolut atmolut::reference atmolut::exr PRIVATE PkgConfig::OIIO atmolut_warnings)

add_executable(atmolut_tool atmolut/main.cpp)
set_target_properties(atmolut_tool PROPERTIES OUTPUT_NAME atmolut)
target_link_libraries(atmolut_tool PRIVATE atmolut_cli CLI11::CLI11 atmolut_warnings)
install(TARGETS atmolut_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# --method glsl: atmolut::gl, built where epoxy and EGL are found.
if(TARGET atmolut::gl)
  target_sources(atmolut_cli PRIVATE atmolut/query_glsl.cpp)
  target_link_libraries(atmolut_cli PRIVATE atmolut::gl)
  target_compile_definitions(atmolut_cli PRIVATE ATMOLUT_HAVE_GL)
endif()
