// The world behind the box: each pixel's ray direction from the camera basis, as
// light_field.frag has it, looked up in the environment (shaders/environment.glsl); alpha 0.
#include "glsl_subset.glsl"
#include "shared/interface.glsl"
#include "shared/light_field_uniforms.glsl"
#include "environment.glsl"

in vec2 vNdc;
out vec4 fragColour;

void main() {
    fragColour = vec4(backgroundRadiance(uForward + vNdc.x * uRight + vNdc.y * uUp), 0.0);
}
