//! `alphashade-app`: the native app (α slider drawn from GPU buffers) is not built yet;
//! until then this binary points to the command line, which does everything headless.

fn main() -> std::process::ExitCode {
    eprintln!(
        "alphashade-app {}: the native app is not part of this build yet.\n\
         Use the command line instead, e.g.\n  \
         alphashade shape examples/data/letter_a.txt --alpha 0.05 -o shape.svg",
        env!("CARGO_PKG_VERSION")
    );
    std::process::ExitCode::from(2)
}
