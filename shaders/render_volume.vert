#version 450
// host/render/scene.cpp (volume_pipeline): one instance a tetrahedron (its corners and its band's
// colour and extinction), drawn as its 4 faces, each wound outwards so that the front faces
// alone are kept (one fragment a tetrahedron a pixel, which integrates the ray through it).
layout(location = 0) in vec3 c0;
layout(location = 1) in vec3 c1;
layout(location = 2) in vec3 c2;
layout(location = 3) in vec3 c3;
layout(location = 4) in vec4 band;  // rgb, extinction per unit length
layout(push_constant) uniform Camera {
    mat4 view_projection;
    vec4 eye;
} camera;
layout(location = 0) out vec3 world;
layout(location = 1) flat out vec3 p0;
layout(location = 2) flat out vec3 p1;
layout(location = 3) flat out vec3 p2;
layout(location = 4) flat out vec3 p3;
layout(location = 5) flat out vec4 colour;

void main() {
    const vec3 c[4] = vec3[4](c0, c1, c2, c3);
    // Face f is the one opposite corner 3 - f; its corners in outward order.
    const int face = gl_VertexIndex / 3, k = gl_VertexIndex % 3, opposite = 3 - face;
    int corners[3];
    int n = 0;
    for (int i = 0; i < 4; ++i)
        if (i != opposite) corners[n++] = i;
    const vec3 a = c[corners[0]], b = c[corners[1]], d = c[corners[2]];
    if (dot(cross(b - a, d - a), c[opposite] - a) > 0.0) {  // inwards: swap two corners
        const int t = corners[1];
        corners[1] = corners[2];
        corners[2] = t;
    }
    world = c[corners[k]];
    p0 = c0;
    p1 = c1;
    p2 = c2;
    p3 = c3;
    colour = band;
    gl_Position = camera.view_projection * vec4(world, 1.0);
}
