// Workgroup-wide exclusive scan of one 64-bit value per invocation, in shared memory
// (Hillis-Steele: 8 steps; no subgroup operations, whose width varies, and no loops that
// depend on other workgroups).
shared uint64_t scan_shared[256];

uint64_t workgroup_exclusive_scan(uint64_t x, out uint64_t total) {
    const uint l = gl_LocalInvocationID.x;
    scan_shared[l] = x;
    barrier();
    for (uint offset = 1; offset < 256; offset <<= 1) {
        const uint64_t t = l >= offset ? scan_shared[l - offset] : 0ul;
        barrier();
        scan_shared[l] += t;
        barrier();
    }
    total = scan_shared[255];
    return scan_shared[l] - x;
}
