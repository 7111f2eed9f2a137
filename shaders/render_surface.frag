#version 450
// A headlight: Lambert and a little Blinn-Phong, both sides of the surface lit alike (an
// isosurface's normal points towards lower values, which may face away from the camera).
layout(location = 0) in vec3 world;
layout(location = 1) in vec3 world_normal;
layout(push_constant) uniform Camera {
    mat4 view_projection;
    vec4 eye;
} camera;
layout(location = 0) out vec4 color;

void main() {
    const vec3 to_eye = normalize(camera.eye.xyz - world);
    // A vertex of degenerate triangles only has no normal: it faces the camera.
    vec3 n = dot(world_normal, world_normal) > 0.0 ? normalize(world_normal) : to_eye;
    if (dot(n, to_eye) < 0.0) n = -n;
    const float diffuse = max(dot(n, to_eye), 0.0);
    const float specular = pow(diffuse, 40.0);
    const vec3 base = vec3(0.86, 0.76, 0.58);
    color = vec4(base * (0.16 + 0.84 * diffuse) + vec3(0.22 * specular), 1.0);
}
