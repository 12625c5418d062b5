// The view transform as one 3D table (lib/include/cslf/display_lut.h): exposure as a scale,
// the log2 shaper, then one trilinear fetch. Appended after a program that shades
// scene-linear colour, it also supplies main(): that program's own main is renamed
// shadeSceneLinear (#define before its source, player/display_lut.cpp), runs first, and its
// fragColour is taken to the display here, so the light field needs no second pass.
uniform sampler3D uDisplayLut;
uniform float uExposureScale;  // 2^exposure
// 2^low, then the scale and offset that take log2(v + 2^low) to the texture coordinate of the
// lattice point (texel centres); past the ends the edge texels hold (clamp to edge)
uniform vec3 uDisplayShaper;

vec3 displayLut(vec3 linear) {
    vec3 v = max(linear * uExposureScale, 0.0) + uDisplayShaper.x;
    return texture(uDisplayLut, log2(v) * uDisplayShaper.y + uDisplayShaper.z).rgb;
}

#ifdef CSLF_DISPLAY_WRAP
void shadeSceneLinear();
void main() {
    shadeSceneLinear();
    fragColour.rgb = displayLut(fragColour.rgb);
}
#endif
