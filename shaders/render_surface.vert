#version 450
// host/render/scene.cpp: a surface with per-vertex normals (render_normals.comp's fixed-point
// sums), seen by one camera.
layout(location = 0) in vec3 position;
layout(location = 1) in ivec3 normal;
layout(push_constant) uniform Camera {
    mat4 view_projection;
    vec4 eye;  // xyz: the camera's position (the headlight)
} camera;
layout(location = 0) out vec3 world;
layout(location = 1) out vec3 world_normal;

void main() {
    world = position;
    world_normal = vec3(normal);
    gl_Position = camera.view_projection * vec4(position, 1.0);
}
