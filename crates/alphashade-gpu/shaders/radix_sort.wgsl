// radix_sort: stable LSD radix sort of (key, payload) pairs by 32-bit keys, 4 bits a pass.
// Portable by construction: reduce-then-scan (count → scan → scatter), no decoupled
// look-back, no spin waits, no subgroup operations, 8.5 KiB of workgroup memory (inside
// WebGPU's default 16 KiB). CPU mirror: `radix_sort::sort_cpu` (a stable sort by key).
//
//   make_keys  keys = the f32 filtration values as integers that sort like them (a
//              non-negative value's bits with the sign bit set, a negative one's complement;
//              −0 as +0); payload = the element's position. The host lays out the vertices
//              (weighted families), the edges and the triangles one after the other, each
//              padded to a whole tile (PAD_KEY, dropped after the sort): a stable sort keeps
//              faces first at equal value, as on the CPU.
//   count      tile_counts[digit · tiles + tile] = elements of that digit in the tile
//   (scan)     exclusive prefix of tile_counts: compact.wgsl's scan_blocks
//   scatter    each element to tile_counts[digit · tiles + tile] + its rank in the tile
//
// Arrays larger than one storage binding are walked in windows of whole tiles: `count` and
// `make_keys` run once a window (indices within it, `first_tile` placing its counts), and
// `scatter` once a (source, destination) pair of windows, writing only the elements whose
// position falls in the destination (one window: one dispatch, as without windows).
#import precision
#import scan

const THREADS = 128u;
const SCAN_WIDTH = THREADS;
const PER_THREAD = 8u;
const TILE = 1024u; // THREADS * PER_THREAD
const DIGITS = 16u;
const PAD_KEY = 0xffffffffu;
// Set by the host when the keys span more than one window: only then does a scatter test
// whether a position falls in its destination window (a cost on every element otherwise).
override windowed: bool = true;

struct Params {
    count: u32,      // elements of this (source) window
    grid_width: u32,
    shift: u32,
    tiles: u32,      // tiles of the whole array: the stride of tile_counts
    first_tile: u32, // the window's first tile in the whole array
    dst_first: u32,  // scatter: the destination window's first element
    dst_count: u32,  // scatter: its length
    valid: u32,      // make_keys: elements with a value; the rest of the window is padding
    payload: u32,    // make_keys: the payload of element 0 (element i gets payload + i)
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
@group(0) @binding(6) var<storage, read> simplex_value: array<real>; // edges' or triangles'

var<workgroup> histogram: array<atomic<u32>, 16>;
var<workgroup> ranks: array<u32, 2048>; // [digit * THREADS + thread]
var<workgroup> partial: array<u32, 128>;

// CPU mirror: `filtration::sort_key` (on the f64 value).
fn order_key(value: f32) -> u32 {
    let bits = bitcast<u32>(value);
    if (bits == 0x80000000u) {
        return 0x80000000u; // −0 sorts as +0
    }
    if ((bits >> 31u) == 0u) {
        return bits | 0x80000000u;
    }
    return ~bits;
}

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
        keys_out[i] = PAD_KEY;
        if (i < params.valid) {
            keys_out[i] = order_key(f32(simplex_value[i]));
        }
        values_out[i] = params.payload + i;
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
    if (tile * TILE >= params.count) {
        return; // uniform per workgroup: barriers stay in uniform control flow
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
        tile_counts[lid * params.tiles + params.first_tile + tile] = atomicLoad(&histogram[lid]);
    }
}

@compute @workgroup_size(128)
fn scatter(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let tile = tile_index(wid);
    if (tile * TILE >= params.count) {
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
    scan_inclusive(lid);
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
            let position = tile_counts[d * params.tiles + params.first_tile + tile] + rank;
            if (!windowed || (position >= params.dst_first && position - params.dst_first < params.dst_count)) {
                keys_out[position - params.dst_first] = keys_in[i];
                values_out[position - params.dst_first] = values_in[i];
            }
        }
    }
}
