// Inclusive Hillis–Steele scan of the workgroup array `partial` over its first SCAN_WIDTH
// entries (the importing kernel declares both): log2(SCAN_WIDTH) steps, every barrier in
// uniform control flow. Ends with a barrier: every thread may read the result.
fn scan_inclusive(lid: u32) {
    for (var offset = 1u; offset < SCAN_WIDTH; offset = offset * 2u) {
        workgroupBarrier();
        var add = 0u;
        if (lid >= offset) {
            add = partial[lid - offset];
        }
        workgroupBarrier();
        partial[lid] = partial[lid] + add;
    }
    workgroupBarrier();
}
