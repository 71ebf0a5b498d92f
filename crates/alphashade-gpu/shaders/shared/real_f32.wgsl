// The f32 tier: re-centred, rescaled coordinates in f32 (adapters without SHADER_F64).
alias real = f32;
// f32 flags every determinant below 1/16 of its terms.
const ILL_CONDITIONED_RATIO = 0.0625;
// The coordinates are rounded (by up to 2^-24 on [-1, 1]²), which moves a flat triangle's
// determinant by ~2^-23 · Σ|components|: flagged when that could move its value by more
// than ~1e-4.
const INPUT_ROUNDING = 0.001;
