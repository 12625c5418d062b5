// What a ray that hits nothing sees (lib/include/cslf/environment_map.h, docs/conventions.md):
// with CSLF_ENVIRONMENT 1 the equirectangular environment map, sampled bilinearly (GL_REPEAT
// in u across the -X seam, GL_CLAMP_TO_EDGE in v, no mipmaps), else one colour.
const float kPi = 3.14159265358979;

// Blender's environment-texture mapping; equirectUv in lib/src/environment_map.cpp.
vec2 equirectUv(vec3 d) {
    float horizontal = length(d.xy);
    float longitude = horizontal > 0.0 ? atan(d.y, d.x) : 0.0;  // atan(0, 0) is undefined
    float latitude = atan(d.z, horizontal);
    return vec2(0.5 - longitude / (2.0 * kPi), 0.5 + latitude / kPi);
}

#if CSLF_ENVIRONMENT
layout(binding = kEnvironmentUnit) uniform sampler2D uEnvironment;
vec3 backgroundRadiance(vec3 d) { return textureLod(uEnvironment, equirectUv(d), 0.0).rgb; }
#else
uniform vec3 uBackground;
vec3 backgroundRadiance(vec3 d) { return uBackground; }
#endif
