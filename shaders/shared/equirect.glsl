// The equirectangular mapping of environment maps, Blender's environment-texture mapping
// (docs/conventions.md, "Environment"). Common subset of C++ and GLSL (shared/README.md).

const real kPi = 3.14159265358979323846;

// (u, v) of a direction: u from the longitude (+X at 0.5, +Y at 0.25), v from the latitude.
// The latitude is atan of the height over the horizontal length: exact to the poles, unlike
// asin(d.z / |d|).
vec2 equirectUv(vec3 d) {
    real horizontal = length(vec2(d.x, d.y));
    real longitude = horizontal > 0.0 ? atan(d.y, d.x) : 0.0;  // atan(0, 0) is undefined
    real latitude = atan(d.z, horizontal);
    return vec2(0.5 - longitude / (2.0 * kPi), 0.5 + latitude / kPi);
}

// The unit direction of (u, v): the inverse of equirectUv.
vec3 equirectDirection(vec2 uv) {
    real longitude = (0.5 - uv.x) * 2.0 * kPi;
    real latitude = (uv.y - 0.5) * kPi;
    return vec3(cos(latitude) * cos(longitude), cos(latitude) * sin(longitude), sin(latitude));
}
