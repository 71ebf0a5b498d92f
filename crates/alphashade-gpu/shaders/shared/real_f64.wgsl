// The f64 tier: the kernels compute in the input's own doubles.
alias real = f64;
