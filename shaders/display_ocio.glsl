// displayLut() through OpenColorIO's own GLSL (cslfOcio and its LUT samplers, generated at run
// time before this source), for the transforms a baked table cannot follow (False Color): the
// full-screen pass then takes every frame (shaders/display_transform.frag, after this).
uniform float uExposureScale;  // 2^exposure

vec3 displayLut(vec3 linear) { return cslfOcio(vec4(linear * uExposureScale, 1.0)).rgb; }
