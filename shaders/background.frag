// The world behind the box: each pixel's ray direction from the camera basis, as
// light_field.frag has it, looked up in the environment (shaders/environment.glsl); alpha 0.
#include "glsl_subset.glsl"
#include "shared/interface.glsl"
#include "shared/light_field_uniforms.glsl"
#include "environment.glsl"

out vec4 fragColour;

void main() {
    vec2 ndc = 2.0 * (gl_FragCoord.xy - uViewportOrigin) / uViewportSize - 1.0;
    fragColour = vec4(backgroundRadiance(uForward + ndc.x * uRight + ndc.y * uUp), 0.0);
}
