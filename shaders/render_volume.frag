#version 450
// The ray from the eye through this pixel, clipped to the tetrahedron by its four face planes:
// the length inside, and the light it lets through, exp(-extinction * length) (an emission-
// absorption ray integral with the band's colour constant in the cell). Premultiplied, for
// back-to-front "over" blending of the sorted cells.
layout(location = 0) in vec3 world;
layout(location = 1) flat in vec3 p0;
layout(location = 2) flat in vec3 p1;
layout(location = 3) flat in vec3 p2;
layout(location = 4) flat in vec3 p3;
layout(location = 5) flat in vec4 colour;
layout(push_constant) uniform Camera {
    mat4 view_projection;
    vec4 eye;
} camera;
layout(location = 0) out vec4 result;

void main() {
    const vec3 p[4] = vec3[4](p0, p1, p2, p3);
    const vec3 origin = camera.eye.xyz, dir = normalize(world - origin);
    float enter = 0.0, leave = 1e30;
    for (int f = 0; f < 4; ++f) {  // the plane of the face opposite corner f
        const vec3 a = p[(f + 1) % 4], b = p[(f + 2) % 4], c = p[(f + 3) % 4];
        vec3 n = cross(b - a, c - a);
        if (dot(n, p[f] - a) > 0.0) n = -n;  // outwards
        const float along = dot(dir, n), at = dot(a - origin, n) / (along != 0.0 ? along : 1e-30);
        if (along < 0.0) enter = max(enter, at);
        else if (along > 0.0) leave = min(leave, at);
    }
    // A cell of (nearly) no volume, where a level equals grid values, has planes that do not
    // bound a chord: none is longer than the cell's longest edge.
    float longest = 0.0;
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) longest = max(longest, distance(p[i], p[j]));
    const float alpha = 1.0 - exp(-colour.a * clamp(leave - enter, 0.0, longest));
    result = vec4(colour.rgb * alpha, alpha);
}
