find_package(GTest CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)  # test_exr writes deliberately wrong files itself
include(GoogleTest)

# One binary per label; gtest_discover_tests gives each test case its own CTest entry.
add_executable(atmolut_unit_tests test_params.cpp test_geometry.cpp test_reference.cpp test_query.cpp
  test_exr.cpp test_in_scatter_exr.cpp test_half.cpp test_parametrization.cpp test_optical_depth_lut.cpp
  test_fast_exp.cpp test_phase_moments.cpp test_transfer_source.cpp test_transfer_table.cpp test_sky_pass.cpp
  test_views.cpp test_display.cpp test_compare.cpp test_render_options.cpp test_bench.cpp
  test_hard_inputs.cpp)
target_link_libraries(atmolut_unit_tests PRIVATE atmolut::atmolut atmolut::reference atmolut::exr atmolut_cli OpenEXR::OpenEXR nlohmann_json::nlohmann_json GTest::gtest_main atmolut_warnings)
gtest_discover_tests(atmolut_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(atmolut_accuracy_tests test_lut.cpp test_methods.cpp test_scattering.cpp test_monte_carlo.cpp test_multiple.cpp
  test_glsl.cpp test_render.cpp)
target_link_libraries(atmolut_accuracy_tests PRIVATE atmolut::atmolut atmolut::reference atmolut::exr atmolut_cli
  GTest::gtest_main atmolut_warnings)
# Some accuracy tests check internal quadratures on synthetic tables.
target_include_directories(atmolut_accuracy_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib)
# NO_PRETTY_VALUES: a parameterized case's CTest name is its gtest name (".../earth"), without
# the "  # GetParam() = earth" comment that CMake would append to it.
gtest_discover_tests(atmolut_accuracy_tests NO_PRETTY_VALUES PROPERTIES LABELS accuracy DISCOVERY_TIMEOUT 60)

# Bakes sized to an error budget: a binary of its own (it bakes some twenty small sets and
# builds alone), in the accuracy label with the other tests against the reference.
add_executable(atmolut_size_search_tests test_size_search.cpp)
target_link_libraries(atmolut_size_search_tests PRIVATE atmolut::atmolut atmolut::reference GTest::gtest_main atmolut_warnings)
gtest_discover_tests(atmolut_size_search_tests PROPERTIES LABELS accuracy DISCOVERY_TIMEOUT 60)

# Tight Monte Carlo runs (minutes): ctest --preset long.
add_executable(atmolut_long_tests test_monte_carlo.cpp test_multiple.cpp)
target_compile_definitions(atmolut_long_tests PRIVATE ATMOLUT_LONG_TESTS)
target_link_libraries(atmolut_long_tests PRIVATE atmolut::atmolut atmolut::reference GTest::gtest_main atmolut_warnings)
# Prefixed: test_multiple.cpp and test_monte_carlo.cpp are in both binaries, and CTest entries of
# the same name share their properties (the long label took the accuracy entries out of CI).
gtest_discover_tests(atmolut_long_tests TEST_PREFIX "long." NO_PRETTY_VALUES PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)

# The command line's exit codes as a script sees them (0, 1 from compare, 2 with one line on stderr).
if(TARGET atmolut_tool)
  add_test(NAME cli.exit_codes COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:atmolut_tool>
                                       ${CMAKE_CURRENT_BINARY_DIR}/cli_exit_codes)
  set_tests_properties(cli.exit_codes PROPERTIES LABELS unit TIMEOUT 300)
endif()

# The installed package works from a separate project: install to a scratch prefix, then
# configure, build and run tests/package against it.
add_test(NAME package.find_package
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)
set_tests_properties(package.find_package PROPERTIES LABELS package TIMEOUT 600)

# atmolut::gl on a headless context (llvmpipe without a GPU), held to OpenGL 4.1 by Mesa's
# overrides so that anything newer fails here as it would on a 4.1 driver.
if(TARGET atmolut::gl)
  add_executable(atmolut_gl_tests test_gl.cpp test_gl_evaluator.cpp test_gl_accuracy.cpp)
  target_include_directories(atmolut_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/gl)  # render_target.h
  target_link_libraries(atmolut_gl_tests PRIVATE atmolut::gl atmolut::reference PkgConfig::EPOXY GTest::gtest_main
    atmolut_warnings)
  if(TARGET atmolut_viewer_core)  # atmolut-viewer's frame against LutSet, its display pass against display.h
    target_sources(atmolut_gl_tests PRIVATE test_viewer.cpp test_viewer_display.cpp test_viewer_objects.cpp)
    target_include_directories(atmolut_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/common)
    target_link_libraries(atmolut_gl_tests PRIVATE atmolut_viewer_core)
  endif()
  # Listed from the sources at configure time: gtest_discover_tests would split ENVIRONMENT's list.
  gtest_add_tests(TARGET atmolut_gl_tests TEST_LIST atmolut_gl_test_names)
  set_tests_properties(${atmolut_gl_test_names} PROPERTIES LABELS gl
    ENVIRONMENT "MESA_GL_VERSION_OVERRIDE=4.1;MESA_GLSL_VERSION_OVERRIDE=410;EGL_PLATFORM=surfaceless")
endif()

# atmolut-viewer's GL-free window parts: the camera, the atmosphere edits, the bake worker.
if(TARGET atmolut_viewer_controls)
  add_executable(atmolut_viewer_unit_tests test_camera.cpp test_bake_worker.cpp)
  target_link_libraries(atmolut_viewer_unit_tests PRIVATE atmolut_viewer_controls GTest::gtest_main atmolut_warnings)
  gtest_discover_tests(atmolut_viewer_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# atmolut-viewer's window under Xvfb (Mesa's llvmpipe through GLX, held to 4.1 like the GL
# tests): it opens, draws a few frames and exits 0; and a re-bake swapped in while it runs (two
# parameter changes, the second made while the first bakes), with small tables to be quick.
if(TARGET atmolut_viewer_window)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    set(viewer_small_config ${CMAKE_CURRENT_BINARY_DIR}/viewer_small_tables.json)
    file(WRITE ${viewer_small_config} [=[{"preset": "earth", "luts": {"transmittance": {"mu": 64, "r": 32},
 "scattering": {"nu": 2, "mu_s": 8, "mu": 32, "r": 8}, "irradiance": {"mu_s": 16, "r": 4}}}
]=])
    add_test(NAME viewer.window.frames
      COMMAND ${XVFB_RUN} -a $<TARGET_FILE:atmolut_viewer> --preset earth --view ground-noon --size 320x180
              --quit-after-frames 5)
    add_test(NAME viewer.window.rebake
      COMMAND ${XVFB_RUN} -a $<TARGET_FILE:atmolut_viewer> --config ${viewer_small_config} --view sunset
              --size 160x90 --quit-after-frames 3 --rebake-test)
    # One X server at a time: two `xvfb-run -a` starting together can pick the same display.
    set_tests_properties(viewer.window.frames viewer.window.rebake PROPERTIES LABELS gl TIMEOUT 300
      RESOURCE_LOCK xvfb ENVIRONMENT "MESA_GL_VERSION_OVERRIDE=4.1;MESA_GLSL_VERSION_OVERRIDE=410")
  else()
    message(STATUS "atmolut: xvfb-run not found: the viewer's window tests are not registered")
  endif()
endif()

# The shared GLSL compiles as one GLSL 4.10 fragment shader, in ATMOLUT_GLSL_FILES' order
# (shaders/CMakeLists.txt), plain and with ATMO_MANUAL_FILTER.
find_program(GLSLANG_VALIDATOR glslangValidator)
if(GLSLANG_VALIDATOR)
  add_test(NAME glsl.compiles_as_410
    COMMAND ${CMAKE_COMMAND} -DVALIDATOR=${GLSLANG_VALIDATOR} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders/atmolut
            "-DFILES=${ATMOLUT_GLSL_FILES}" -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
            -DDISPLAY_GLSL=${PROJECT_SOURCE_DIR}/apps/common/display.glsl
            -P ${CMAKE_CURRENT_SOURCE_DIR}/glsl_check.cmake)
  set_tests_properties(glsl.compiles_as_410 PROPERTIES LABELS glsl)
else()
  message(STATUS "atmolut: glslangValidator not found: the GLSL compile test is not registered")
endif()
