#version 450
// host/render/scene.cpp (VertexNormals): each triangle adds its normal, weighted by its area,
// to its three corners. In fixed point: integer sums are the same whatever order the
// invocations run in, so the offscreen renderer and the viewer shade alike, bit for bit.
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Positions { float position[]; };
layout(std430, binding = 1) readonly buffer Indices { uint index[]; };
layout(std430, binding = 2) buffer Normals { int normal[]; };
layout(push_constant) uniform Push {
    uint triangles;
    float scale;  // 2^22 / (the cell's diagonal)^2
} push;

vec3 corner(uint v) { return vec3(position[3 * v], position[3 * v + 1], position[3 * v + 2]); }

void main() {
    const uint t = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 64 + gl_LocalInvocationID.x;
    if (t >= push.triangles) return;
    const uint a = index[3 * t], b = index[3 * t + 1], c = index[3 * t + 2];
    const vec3 pa = corner(a);
    const ivec3 n = ivec3(cross(corner(b) - pa, corner(c) - pa) * push.scale);  // twice the area along the normal
    if (n == ivec3(0)) return;
    for (int k = 0; k < 3; ++k) {
        atomicAdd(normal[3 * a + k], n[k]);
        atomicAdd(normal[3 * b + k], n[k]);
        atomicAdd(normal[3 * c + k], n[k]);
    }
}
