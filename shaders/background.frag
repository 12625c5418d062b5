// The world behind the box: each pixel's ray direction from the camera basis, as
// light_field.frag has it, looked up in the environment (shaders/environment.glsl); alpha 0.
#include "shared/interface.glsl"
#include "environment.glsl"

uniform vec3 uForward;
uniform vec3 uRight;
uniform vec3 uUp;
uniform vec2 uViewportSize;
uniform vec2 uViewportOrigin;  // the viewport's corner in the framebuffer
out vec4 fragColour;

void main() {
    vec2 ndc = 2.0 * (gl_FragCoord.xy - uViewportOrigin) / uViewportSize - 1.0;
    fragColour = vec4(backgroundRadiance(uForward + ndc.x * uRight + ndc.y * uUp), 0.0);
}
