// What a ray that hits nothing sees (lib/include/cslf/environment_map.h, docs/conventions.md):
// with CSLF_ENVIRONMENT 1 the equirectangular environment map, sampled bilinearly (GL_REPEAT
// in u across the -X seam, GL_CLAMP_TO_EDGE in v, no mipmaps), else one colour.
#include "glsl_subset.glsl"
#include "shared/interface.glsl"
#include "shared/light_field_uniforms.glsl"
#include "shared/equirect.glsl"

#if CSLF_ENVIRONMENT
layout(binding = kEnvironmentUnit) uniform sampler2D uEnvironment;
vec3 backgroundRadiance(vec3 d) { return textureLod(uEnvironment, equirectUv(d), 0.0).rgb; }
#else
vec3 backgroundRadiance(vec3 d) { return uBackground; }
#endif
