#version 450
// host/examples/render_offscreen.cpp: draws the extracted triangles straight from the buffers
// the extractor wrote (positions: 3 floats a vertex).
layout(location = 0) in vec3 position;
layout(push_constant) uniform Camera { mat4 view_projection; } camera;
layout(location = 0) out vec3 world;

void main() {
    world = position;
    gl_Position = camera.view_projection * vec4(position, 1.0);
}
