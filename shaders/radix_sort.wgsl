// radix_sort: stable LSD radix sort of (key, payload) pairs by 32-bit keys, 4 bits a pass.
// Portable by construction: reduce-then-scan (count → scan → scatter), no decoupled
// look-back, no spin waits, no subgroup operations, 8.5 KiB of workgroup memory (inside
// WebGPU's default 16 KiB). CPU mirror: `radix_sort::sort_cpu` (a stable sort by key).
//
//   make_keys  keys = f32 bits of the filtration values (monotone for values ≥ 0); payload =
//              edge id, or triangle id | 0x80000000 (edges first at equal value, as the CPU)
//   count      tile_counts[digit · tiles + tile] = elements of that digit in the tile
//   (scan)     exclusive prefix of tile_counts: compact.wgsl's scan_blocks
//   scatter    each element to tile_counts[digit · tiles + tile] + its rank in the tile
alias real = f64;

const THREADS = 128u;
const PER_THREAD = 8u;
const TILE = 1024u; // THREADS * PER_THREAD
const DIGITS = 16u;
const TRIANGLE = 0x80000000u;

struct Params {
    count: u32,
    grid_width: u32,
    shift: u32,
    tiles: u32,
    edges: u32, // make_keys: elements below this are edges, the rest triangles
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> keys_in: array<u32>;
@group(0) @binding(2) var<storage, read> values_in: array<u32>;
@group(0) @binding(3) var<storage, read_write> keys_out: array<u32>;
@group(0) @binding(4) var<storage, read_write> values_out: array<u32>;
@group(0) @binding(5) var<storage, read_write> tile_counts: array<u32>;
@group(0) @binding(6) var<storage, read> edge_value: array<real>;
@group(0) @binding(7) var<storage, read> triangle_value: array<real>;

var<workgroup> histogram: array<atomic<u32>, 16>;
var<workgroup> ranks: array<u32, 2048>; // [digit * THREADS + thread]
var<workgroup> partial: array<u32, 128>;

fn tile_index(wid: vec3<u32>) -> u32 {
    return wid.x + wid.y * params.grid_width;
}

@compute @workgroup_size(128)
fn make_keys(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let base = tile_index(wid) * TILE + lid * PER_THREAD;
    for (var k = 0u; k < PER_THREAD; k++) {
        let i = base + k;
        if (i >= params.count) {
            return;
        }
        if (i < params.edges) {
            keys_out[i] = bitcast<u32>(f32(edge_value[i]));
            values_out[i] = i;
        } else {
            let t = i - params.edges;
            keys_out[i] = bitcast<u32>(f32(triangle_value[t]));
            values_out[i] = t | TRIANGLE;
        }
    }
}

fn digit_of(i: u32) -> u32 {
    if (i >= params.count) {
        return DIGITS; // past the end: no digit
    }
    return (keys_in[i] >> params.shift) & (DIGITS - 1u);
}

@compute @workgroup_size(128)
fn count(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let tile = tile_index(wid);
    if (tile >= params.tiles) {
        return;
    }
    if (lid < DIGITS) {
        atomicStore(&histogram[lid], 0u);
    }
    workgroupBarrier();
    let base = tile * TILE + lid * PER_THREAD;
    for (var k = 0u; k < PER_THREAD; k++) {
        let d = digit_of(base + k);
        if (d < DIGITS) {
            atomicAdd(&histogram[d], 1u); // a sum: its order does not matter
        }
    }
    workgroupBarrier();
    if (lid < DIGITS) {
        tile_counts[lid * params.tiles + tile] = atomicLoad(&histogram[lid]);
    }
}

@compute @workgroup_size(128)
fn scatter(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let tile = tile_index(wid);
    if (tile >= params.tiles) {
        return;
    }
    let base = tile * TILE + lid * PER_THREAD;
    var mine: array<u32, 16>;
    for (var d = 0u; d < DIGITS; d++) {
        mine[d] = 0u;
    }
    for (var k = 0u; k < PER_THREAD; k++) {
        let d = digit_of(base + k);
        if (d < DIGITS) {
            mine[d] += 1u;
        }
    }
    for (var d = 0u; d < DIGITS; d++) {
        ranks[d * THREADS + lid] = mine[d];
    }
    workgroupBarrier();
    // Exclusive scan of `ranks` in digit-major order: thread t owns entries 16t … 16t+15.
    var own: array<u32, 16>;
    var sum = 0u;
    for (var j = 0u; j < DIGITS; j++) {
        own[j] = sum;
        sum += ranks[lid * DIGITS + j];
    }
    partial[lid] = sum;
    for (var offset = 1u; offset < THREADS; offset = offset * 2u) {
        workgroupBarrier();
        var add = 0u;
        if (lid >= offset) {
            add = partial[lid - offset];
        }
        workgroupBarrier();
        partial[lid] = partial[lid] + add;
    }
    workgroupBarrier();
    let before = partial[lid] - sum;
    for (var j = 0u; j < DIGITS; j++) {
        ranks[lid * DIGITS + j] = before + own[j];
    }
    workgroupBarrier();
    // ranks[d·THREADS + t] − ranks[d·THREADS] = elements of digit d in threads before t.
    var seen: array<u32, 16>;
    for (var d = 0u; d < DIGITS; d++) {
        seen[d] = 0u;
    }
    for (var k = 0u; k < PER_THREAD; k++) {
        let i = base + k;
        let d = digit_of(i);
        if (d < DIGITS) {
            let rank = ranks[d * THREADS + lid] - ranks[d * THREADS] + seen[d];
            seen[d] += 1u;
            let position = tile_counts[d * params.tiles + tile] + rank;
            keys_out[position] = keys_in[i];
            values_out[position] = values_in[i];
        }
    }
}
