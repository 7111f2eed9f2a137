#version 450
#extension GL_GOOGLE_include_directive : require
// The workgroups of a dispatch whose size a pass before it computed (vkCmdDispatchIndirect), so
// that the host need not read that size back between passes: dispatch.first invocations for each
// of `count` elements, in the 256-wide workgroups of common.glsl, as a 2D grid of at most 65,535
// a row (the least maxComputeWorkGroupCount any device has). One invocation.
#include "common.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Count { uint64_t count; };
layout(std430, set = 0, binding = 2) writeonly buffer Args { uint groups_xyz[3]; };

void main() {
    if (invocation_index() >= dispatch.count) return;
    const uint64_t groups = (count * dispatch.first + WORKGROUP_SIZE - 1) / WORKGROUP_SIZE;
    const uint64_t x = min(groups, uint64_t(65535));
    groups_xyz[0] = uint(x);
    groups_xyz[1] = x == 0 ? 0u : uint((groups + x - 1) / x);
    groups_xyz[2] = 1u;
}
