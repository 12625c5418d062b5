// One triangle over the whole viewport, from gl_VertexID: the background pass. vNdc, the
// pixel's place in the viewport, for passes that make rays (not gl_FragCoord: light_field.vert).
out vec2 vNdc;

void main() {
    vec2 corner = vec2((gl_VertexID & 1) != 0 ? 3.0 : -1.0, (gl_VertexID & 2) != 0 ? 3.0 : -1.0);
    vNdc = corner;
    gl_Position = vec4(corner, 0.0, 1.0);
}
