// The f32 tier: re-centred, rescaled coordinates and values in f32 (adapters without
// SHADER_F64).
alias real = f32;
