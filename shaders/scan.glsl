// Workgroup-wide exclusive scan of one 64-bit value per invocation, in shared memory
// (Hillis-Steele; no subgroup operations, whose width varies, and no loops that depend on
// other workgroups). A block of 1024 values takes 64 invocations of 16 values each: fewer
// barriers to pass than with 256 of 4, and barriers are what costs on lavapipe.
const uint kPerInvocation = 1024 / WORKGROUP_SIZE;
shared uint64_t scan_shared[WORKGROUP_SIZE];

uint64_t workgroup_exclusive_scan(uint64_t x, out uint64_t total) {
    const uint l = gl_LocalInvocationID.x;
    scan_shared[l] = x;
    barrier();
    for (uint offset = 1; offset < WORKGROUP_SIZE; offset <<= 1) {
        const uint64_t t = l >= offset ? scan_shared[l - offset] : 0ul;
        barrier();
        scan_shared[l] += t;
        barrier();
    }
    total = scan_shared[WORKGROUP_SIZE - 1];
    return scan_shared[l] - x;
}
