# Joins "#version 410 core", the shared GLSL files in order and a main that calls the functions
# an engine calls into one fragment shader, and has glslangValidator compile it: as it is, and
# with ATMO_MANUAL_FILTER (the hand-blended 4D lookups).
# Has glslangValidator compile one fragment shader; a rejection fails the test with its log.
function(validate file)
  execute_process(COMMAND ${VALIDATOR} -S frag ${file} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "glslangValidator rejects ${file}:\n${stdout}${stderr}")
  endif()
  message("glslangValidator accepts ${file}")
endfunction()

set(library "")
foreach(file IN LISTS FILES)
  file(READ ${SHADER_DIR}/${file} text)
  string(APPEND library "// ---- ${file}\n${text}\n")
endforeach()
set(main "out vec4 color;
uniform sampler2D sky_rest, sky_mie;
void main() {
  vec3 up = vec3(0.0, 0.0, 1.0), view = vec3(0.6, 0.0, 0.8), sun = vec3(0.0, 0.6, 0.8), t, r;
  vec3 sum = atmo_sky_radiance(1.0, up, view, sun, true, t) + atmo_radiance_to_point(1.0, up, view, 1e4, sun, false, t);
  atmo_view(1.0, 0.5, 0.7, 0.3, -1.0, true, r, t);
  sum += r + atmo_transmittance_to_top(10.0, 0.2) + atmo_transmittance_to_sun(10.0, 0.1) + atmo_sun_irradiance(0.0, 0.3)
       + atmo_sky_irradiance(0.0, 0.3) + atmo_sky_from_view_table(sky_rest, sky_mie, 1.0, up, view, sun)
       + atmo_sun_disk_radiance(view, sun) + atmo_transmittance_from_view_table(sky_rest, 1.0, up, view)
       + atmo_irradiance_from_table(sky_mie, 1e4, 1.0, 0.3);
  vec4 rest4, mie4;
  atmo_sky_view_texels(3, 4, 192, 108, 1.0, 0.7, true, rest4, mie4);
  sum += rest4.xyz + mie4.xyz + atmo_sky_view_transmittance_texel(4, 108, 1.0).xyz
       + atmo_irradiance_table_texel(3, 4, 512, 16, 1e4).xyz;
  color = vec4(sum, 1.0);
}
")
foreach(variant IN ITEMS plain manual_filter)
  set(defines "")
  if(variant STREQUAL "manual_filter")
    set(defines "#define ATMO_MANUAL_FILTER\n")
  endif()
  set(out ${OUT_DIR}/atmolut_${variant}.frag)
  file(WRITE ${out} "#version 410 core\n${defines}${library}${main}")
  validate(${out})
endforeach()

# The apps' display rule (apps/common/display.glsl), which the viewer's window compiles.
if(DISPLAY_GLSL)
  file(READ ${DISPLAY_GLSL} display)
  set(out ${OUT_DIR}/display.frag)
  file(WRITE ${out} "#version 410 core\n${display}out vec4 color;
uniform sampler2D linear_image;
uniform float exposure;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 rgb = texelFetch(linear_image, p, 0).xyz;
  color = vec4(display_code(rgb, exposure, p.x, p.y) / 255.0, 1.0);
}
")
  validate(${out})
endif()
