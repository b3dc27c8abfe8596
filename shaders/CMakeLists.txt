# The shared GLSL files in the order an engine concatenates them after its #version line
# (shader_sources() gives the same order). Paths are relative to shaders/atmolut/.
set(ATMOLUT_GLSL_FILES
  atmolut_common.glsl
  atmolut_parametrization.glsl
  atmolut_tables.glsl
  atmolut_integrate.glsl
  atmolut_atmosphere.glsl
  PARENT_SCOPE)
