cmake_minimum_required(VERSION 3.25)
project(atmolut VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Precomputed atmosphere lookup tables for real-time graphics")

# Options a parent project can set before add_subdirectory(atmolut).
option(ATMOLUT_BUILD_APPS "Build the atmolut command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(ATMOLUT_BUILD_VIEWER "Build atmolut-viewer (the GL sample) where atmolut::gl is built" ${PROJECT_IS_TOP_LEVEL})
option(ATMOLUT_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(ATMOLUT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(ATMOLUT_WITH_EXR "Build atmolut::exr (OpenEXR file I/O)" ON)
option(ATMOLUT_WITH_GL "Build atmolut::gl (the GLSL on headless OpenGL 4.1, where epoxy and EGL are found)" ON)
option(ATMOLUT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only.
add_library(atmolut_warnings INTERFACE)
target_compile_options(atmolut_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${ATMOLUT_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(shaders)
add_subdirectory(lib)
set(ATMOLUT_HAVE_GL OFF)  # gl/ turns it on when it builds atmolut::gl
if(ATMOLUT_WITH_GL)
  add_subdirectory(gl)
endif()
if(ATMOLUT_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(ATMOLUT_BUILD_VIEWER AND TARGET atmolut::gl)
  add_subdirectory(apps/viewer)
elseif(ATMOLUT_BUILD_VIEWER)
  message(STATUS "atmolut: atmolut::gl is not built: atmolut-viewer is not built")
endif()
if(ATMOLUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ATMOLUT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- install / export: find_package(atmolut CONFIG) gives atmolut::atmolut, atmolut::exr and atmolut::gl
install(DIRECTORY include/atmolut DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/atmolut/shaders PATTERN CMakeLists.txt EXCLUDE)
install(EXPORT atmolutTargets NAMESPACE atmolut:: FILE atmolutTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/atmolut)
configure_package_config_file(cmake/atmolutConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/atmolutConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/atmolut)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/atmolutConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/atmolutConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/atmolutConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/atmolut)
