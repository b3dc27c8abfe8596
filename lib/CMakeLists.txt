# atmolut::atmolut: the core an engine links (GLM only in its interface): the model, the bake and
# the evaluation. nlohmann_json is header-only and used privately to read configurations; it is
# not needed by code that links the installed library.
add_library(atmolut
  geometry.cpp physics.cpp params.cpp quadrature.cpp ray_partition.cpp parallel.cpp parametrization.cpp
  optical_depth_lut.cpp scattering_lut.cpp half_float.cpp phase_kernels.cpp atmosphere.cpp evaluation.cpp lut_set.cpp
  bake_grid.cpp transfer_sums.cpp bake_scattering.cpp bake_transfer.cpp orders_density.cpp bake_orders.cpp
  bake_irradiance.cpp bake.cpp shader_data.cpp views.cpp files.cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_library(atmolut::atmolut ALIAS atmolut)
# The shared GLSL embedded as strings (shader_sources()), regenerated when a file changes.
list(TRANSFORM ATMOLUT_GLSL_FILES PREPEND ${PROJECT_SOURCE_DIR}/shaders/atmolut/ OUTPUT_VARIABLE atmolut_glsl_paths)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
  COMMAND ${CMAKE_COMMAND} "-DFILES=${atmolut_glsl_paths}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_glsl.cmake
  DEPENDS ${atmolut_glsl_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_glsl.cmake VERBATIM)
target_include_directories(atmolut PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(atmolut PUBLIC glm::glm Threads::Threads
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:atmolut_warnings>)
target_compile_features(atmolut PUBLIC cxx_std_20)
set_target_properties(atmolut PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME atmolut)
install(TARGETS atmolut EXPORT atmolutTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# atmolut::reference: the truth the LUTs are measured against, kept out of the core: converged
# quadrature, the Monte Carlo, the direct methods (seed, raymarch), the accuracy ray sets and the
# search of table sizes for an error budget (it measures against the reference).
add_library(atmolut_reference reference.cpp monte_carlo.cpp methods.cpp accuracy.cpp size_search.cpp)
add_library(atmolut::reference ALIAS atmolut_reference)
target_link_libraries(atmolut_reference PUBLIC atmolut PRIVATE $<BUILD_INTERFACE:atmolut_warnings>)
set_target_properties(atmolut_reference PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME reference)
install(TARGETS atmolut_reference EXPORT atmolutTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# atmolut::exr: baked files (OpenEXR) and their manifest. Separate so that an engine that bakes
# in memory does not link OpenEXR.
if(ATMOLUT_WITH_EXR)
  find_package(OpenEXR CONFIG REQUIRED)
  add_library(atmolut_exr exr_format.cpp exr_table_write.cpp exr_table_read.cpp exr_manifest.cpp exr_staging.cpp
    exr_info.cpp)
  add_library(atmolut::exr ALIAS atmolut_exr)
  target_link_libraries(atmolut_exr PUBLIC atmolut PRIVATE OpenEXR::OpenEXR
    $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:atmolut_warnings>)
  set_target_properties(atmolut_exr PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME exr)
  install(TARGETS atmolut_exr EXPORT atmolutTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
