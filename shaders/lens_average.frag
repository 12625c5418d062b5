// Depth of field and antialiasing in the player (pass_accumulator.h): one pass's image into
// the running mean (the GL blend constant weighs it 1 / (n + 1)), or the mean into the
// window; texel for texel either way.
uniform sampler2D uImage;
out vec4 fragColour;

void main() { fragColour = texelFetch(uImage, ivec2(gl_FragCoord.xy), 0); }
