// compact: the ids of the simplices of one class, in ascending order, for a small readback
// (e.g. only the regular edges of a new α). Reduce-then-scan over blocks of 4096: no
// decoupled look-back, no spin waits, no subgroup operations (portable to lavapipe's
// subgroup of 8 and to any driver). CPU mirror: `compact::compact_cpu`.
//   count_blocks   → block_sums[b] = number of matches in block b
//   scan_blocks    → exclusive prefix of block_sums in place (one workgroup), total at [n]
//   scatter        → ids[offset + rank] = element id
// An array larger than one storage binding is compacted window by window (the host
// concatenates the windows' ids, which keeps them ascending).
//   pack_matches   → ids[first / 32 + w] = bit k set where element 32·w + k matches: the
//                    same answer as a bitmask (one bit an element), no scan and no barrier
//                    (which software rasterizers pay most for); the host expands it.
#import scan

const WORKGROUP = 256u;
const SCAN_WIDTH = WORKGROUP;
// 16 elements a thread: few workgroups, so few barriers (they are what software
// rasterizers pay most for).
const PER_THREAD = 16u;
const BLOCK = 4096u; // WORKGROUP * PER_THREAD

struct Params {
    count: u32,       // elements (of this window)
    grid_width: u32,
    wanted: u32,      // the class to keep
    blocks: u32,      // number of blocks
    first: u32,       // the window's first element: ids are first + index in the window
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> classes: array<u32>;
@group(0) @binding(2) var<storage, read_write> block_sums: array<u32>; // blocks + 1
@group(0) @binding(3) var<storage, read_write> ids: array<u32>;

var<workgroup> partial: array<u32, 256>;
var<workgroup> block_total: atomic<u32>;

fn block_index(wid: vec3<u32>) -> u32 {
    return wid.x + wid.y * params.grid_width;
}

fn matches(i: u32) -> u32 {
    if (i >= params.count) {
        return 0u;
    }
    return select(0u, 1u, classes[i] == params.wanted);
}

// Exclusive scan of `partial` (Hillis–Steele, 8 steps); returns the workgroup total.
fn scan_partial(lid: u32) -> u32 {
    scan_inclusive(lid);
    let inclusive = partial[lid];
    let total = partial[WORKGROUP - 1u];
    workgroupBarrier();
    partial[lid] = inclusive;
    return total;
}

@compute @workgroup_size(256)
fn count_blocks(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let block = block_index(wid);
    if (block >= params.blocks) {
        return; // uniform per workgroup: barriers stay in uniform control flow
    }
    if (lid == 0u) {
        atomicStore(&block_total, 0u);
    }
    workgroupBarrier();
    let base = block * BLOCK + lid * PER_THREAD;
    var n = 0u;
    for (var k = 0u; k < PER_THREAD; k++) {
        n += matches(base + k);
    }
    atomicAdd(&block_total, n); // a sum: its order does not matter
    workgroupBarrier();
    if (lid == 0u) {
        block_sums[block] = atomicLoad(&block_total);
    }
}

@compute @workgroup_size(256)
fn scan_blocks(@builtin(local_invocation_index) lid: u32) {
    // One workgroup walks the block sums in tiles of 1024, carrying the running total.
    var carry = 0u;
    let tiles = (params.blocks + BLOCK - 1u) / BLOCK;
    for (var tile = 0u; tile < tiles; tile++) {
        let base = tile * BLOCK + lid * PER_THREAD;
        var prefix: array<u32, 16>;
        var n = 0u;
        for (var k = 0u; k < PER_THREAD; k++) {
            var v = 0u;
            if (base + k < params.blocks) {
                v = block_sums[base + k];
            }
            prefix[k] = n;
            n += v;
        }
        partial[lid] = n;
        let total = scan_partial(lid);
        let before = partial[lid] - n + carry;
        for (var k = 0u; k < PER_THREAD; k++) {
            if (base + k < params.blocks) {
                block_sums[base + k] = before + prefix[k];
            }
        }
        carry += total;
        workgroupBarrier();
    }
    if (lid == 0u) {
        block_sums[params.blocks] = carry;
    }
}

@compute @workgroup_size(256)
fn scatter(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let block = block_index(wid);
    if (block >= params.blocks) {
        return;
    }
    let base = block * BLOCK + lid * PER_THREAD;
    var n = 0u;
    for (var k = 0u; k < PER_THREAD; k++) {
        n += matches(base + k);
    }
    partial[lid] = n;
    scan_partial(lid);
    var out = block_sums[block] + partial[lid] - n;
    for (var k = 0u; k < PER_THREAD; k++) {
        if (matches(base + k) == 1u) {
            ids[out] = params.first + base + k;
            out += 1u;
        }
    }
}

@compute @workgroup_size(256)
fn pack_matches(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let word = block_index(wid) * WORKGROUP + lid;
    let base = word * 32u;
    if (base >= params.count) {
        return;
    }
    var bits = 0u;
    for (var k = 0u; k < 32u; k++) {
        bits |= matches(base + k) << k;
    }
    ids[params.first / 32u + word] = bits;
}
