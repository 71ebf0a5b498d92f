// Class codes, as alphashade-core's `Class` is numbered; NONE: no simplex (an outer side).
const EXTERIOR = 0u;
const SINGULAR = 1u;
const REGULAR = 2u;
const INTERIOR = 3u;
const NONE = 0xffffffffu;
