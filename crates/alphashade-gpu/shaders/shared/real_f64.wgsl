// The f64 tier: the kernels compute in the input's own doubles.
alias real = f64;
// 2^-10, as alphashade-core's geometry::ILL_CONDITIONED_RATIO: a determinant below this
// share of its terms is refined on the CPU.
const ILL_CONDITIONED_RATIO = 0.0009765625;
// f64 sees the input doubles exactly: no triangle is flagged for its coordinates' rounding.
const INPUT_ROUNDING = 0.0;
