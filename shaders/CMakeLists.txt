# The shared GLSL in the order an engine concatenates it (docs/shaders.md): each file uses only
# what the files before it define.
set(ATMOLUT_GLSL_FILES
  atmolut_common.glsl atmolut_parametrization.glsl atmolut_tables.glsl atmolut_integrate.glsl
  atmolut_atmosphere.glsl atmolut_sky_view.glsl
  PARENT_SCOPE)
