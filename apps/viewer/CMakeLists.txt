# atmolut-viewer: headless screenshots (EGL surfaceless through atmolut::gl) and, where GLFW and
# Dear ImGui are found, the window mode. Added by the top level where atmolut::gl is built.
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)  # Debian's shared libtinygltf (its implementation compiled once)
# pkg-config rather than OpenImageIOConfig.cmake (apps/CMakeLists.txt says why).
pkg_check_modules(VIEWER_OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# The GL-free part: glTF objects, the albedo map, the generated assets' makers.
add_library(atmolut_viewer_objects STATIC objects.cpp albedo_map.cpp assets/procedural.cpp)
target_include_directories(atmolut_viewer_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atmolut_viewer_objects PUBLIC atmolut::atmolut PRIVATE TinyGLTF::TinyGLTF PkgConfig::VIEWER_OIIO
  atmolut_warnings)

# The generated assets, made at build time into the build tree: the viewer's defaults.
add_executable(atmolut_make_assets assets/make_assets.cpp)
set_target_properties(atmolut_make_assets PROPERTIES OUTPUT_NAME atmolut-make-assets)
target_link_libraries(atmolut_make_assets PRIVATE atmolut_viewer_objects CLI11::CLI11 atmolut_warnings)
set(ATMOLUT_VIEWER_ASSET_DIR ${CMAKE_CURRENT_BINARY_DIR}/assets)
set(viewer_assets ${ATMOLUT_VIEWER_ASSET_DIR}/albedo.png ${ATMOLUT_VIEWER_ASSET_DIR}/mountain.gltf
  ${ATMOLUT_VIEWER_ASSET_DIR}/mountain.bin ${ATMOLUT_VIEWER_ASSET_DIR}/sphere.gltf ${ATMOLUT_VIEWER_ASSET_DIR}/sphere.bin)
add_custom_command(OUTPUT ${viewer_assets}
  COMMAND atmolut_make_assets ${ATMOLUT_VIEWER_ASSET_DIR}
  DEPENDS atmolut_make_assets
  COMMENT "atmolut-viewer: generating its albedo map and glTF objects")
add_custom_target(atmolut_viewer_assets ALL DEPENDS ${viewer_assets})

# The scene, its screenshots and the window's display pass as a library too: the GL tests
# render through it.
add_library(atmolut_viewer_core STATIC scene_cpu.cpp scene_gl.cpp image_io.cpp benchmark.cpp display_gl.cpp
  objects_gl.cpp ${PROJECT_SOURCE_DIR}/apps/common/image_write.cpp)
target_include_directories(atmolut_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/gl ${PROJECT_SOURCE_DIR}/apps/common)
target_link_libraries(atmolut_viewer_core PUBLIC atmolut::gl atmolut::reference atmolut_viewer_objects PRIVATE
  PkgConfig::EPOXY PkgConfig::VIEWER_OIIO atmolut_warnings)

# The window's GL-free parts (the camera, the panel's atmosphere edits, the bake worker): the
# unit tests take them without a window system.
add_library(atmolut_viewer_controls STATIC camera.cpp atmosphere_edits.cpp bake_worker.cpp)
target_include_directories(atmolut_viewer_controls PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atmolut_viewer_controls PUBLIC atmolut::atmolut Threads::Threads PRIVATE atmolut_warnings)

add_executable(atmolut_viewer main.cpp)
set_target_properties(atmolut_viewer PROPERTIES OUTPUT_NAME atmolut-viewer)
target_link_libraries(atmolut_viewer PRIVATE atmolut_viewer_core atmolut::exr CLI11::CLI11 atmolut_warnings)
add_dependencies(atmolut_viewer atmolut_viewer_assets)
target_compile_definitions(atmolut_viewer PRIVATE ATMOLUT_VIEWER_ASSET_DIR="${ATMOLUT_VIEWER_ASSET_DIR}")
install(TARGETS atmolut_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${viewer_assets} DESTINATION ${CMAKE_INSTALL_DATADIR}/atmolut/viewer)

# The display rule's GLSL (apps/common/display.glsl, which display.h compiles as C++) for the
# window's display pass, and the comparison methods' (shaders/methods/), as strings.
include(${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
atmolut_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/display_glsl.h atmolut::viewer display_glsl_source
  ${PROJECT_SOURCE_DIR}/apps/common/display.glsl)
atmolut_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/methods_glsl.h atmolut::viewer methods_glsl_source
  ${PROJECT_SOURCE_DIR}/shaders/methods/atmolut_methods.glsl)
target_include_directories(atmolut_viewer_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

# ---- the window mode: GLFW 3.3 and Dear ImGui, whose GLFW and OpenGL 3 backends Debian ships as
# sources (libimgui-dev: the examples' backends, their headers under imgui/backends).
find_package(glfw3 3.3 CONFIG QUIET)
pkg_check_modules(VIEWER_IMGUI QUIET IMPORTED_TARGET imgui)
find_path(ATMOLUT_IMGUI_BACKEND_SOURCES imgui_impl_glfw.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends
  DOC "folder with Dear ImGui's imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp")
find_path(ATMOLUT_IMGUI_BACKEND_HEADERS imgui_impl_glfw.h PATH_SUFFIXES imgui/backends
  DOC "folder with Dear ImGui's imgui_impl_glfw.h and imgui_impl_opengl3.h")
if(NOT TARGET glfw OR NOT VIEWER_IMGUI_FOUND OR NOT ATMOLUT_IMGUI_BACKEND_SOURCES OR NOT ATMOLUT_IMGUI_BACKEND_HEADERS)
  message(STATUS "atmolut: GLFW 3.3, Dear ImGui or its GLFW and OpenGL 3 backend sources not found "
                 "(scripts/setup.sh installs them): atmolut-viewer is built without its window mode")
  return()
endif()

# The two backends from their system path, as they are (no warnings of ours). The OpenGL 3 one
# loads its GL functions itself (imgui_impl_opengl3_loader.h); our code loads through epoxy.
add_library(atmolut_imgui_backends STATIC ${ATMOLUT_IMGUI_BACKEND_SOURCES}/imgui_impl_glfw.cpp
  ${ATMOLUT_IMGUI_BACKEND_SOURCES}/imgui_impl_opengl3.cpp)
target_include_directories(atmolut_imgui_backends SYSTEM PUBLIC ${ATMOLUT_IMGUI_BACKEND_HEADERS})
target_link_libraries(atmolut_imgui_backends PUBLIC PkgConfig::VIEWER_IMGUI glfw PRIVATE ${CMAKE_DL_LIBS})

add_library(atmolut_viewer_window STATIC window.cpp window_panel.cpp)
target_include_directories(atmolut_viewer_window PRIVATE ${PROJECT_SOURCE_DIR}/gl  # render_target.h
  ${PROJECT_SOURCE_DIR}/apps/common)  # display.h
target_link_libraries(atmolut_viewer_window PUBLIC atmolut_viewer_core atmolut_viewer_controls
  PRIVATE atmolut_imgui_backends PkgConfig::EPOXY atmolut_warnings)
target_compile_definitions(atmolut_viewer PRIVATE ATMOLUT_VIEWER_WINDOW)
target_link_libraries(atmolut_viewer PRIVATE atmolut_viewer_window)
