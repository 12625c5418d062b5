// The view transform as a full-screen pass, for frames that are means or composites of
// scene-linear passes (depth of field, stereo): each pixel of the scene-linear frame (uScene)
// through displayLut (shaders/display_lut.glsl, before this source); alpha kept (coverage, or
// -1 for uncovered rays). A plain frame takes the transform inside its own shader instead.
uniform sampler2D uScene;
out vec4 fragColour;

void main() {
    vec4 linear = texelFetch(uScene, ivec2(gl_FragCoord.xy), 0);
    fragColour = vec4(displayLut(linear.rgb), linear.a);
}
