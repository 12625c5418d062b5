// The view transform after the light-field shading: each pixel of the scene-linear frame
// (uScene) times 2^exposure through OpenColorIO's generated cslfDisplay; alpha kept (coverage,
// or -1 for uncovered rays).
uniform sampler2D uScene;
uniform float uExposureScale;
out vec4 fragColour;

void main() {
    vec4 linear = texelFetch(uScene, ivec2(gl_FragCoord.xy), 0);
    fragColour = vec4(cslfDisplay(vec4(linear.rgb * uExposureScale, 1.0)).rgb, linear.a);
}
