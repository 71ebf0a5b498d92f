#![no_main]

#[path = "../bodies.rs"]
mod bodies;

libfuzzer_sys::fuzz_target!(
    init: {
        // The reader catches the LAZ decoder's panics (it trusts corrupt streams) and returns
        // an error: libFuzzer's hook would abort on them before they are caught. A panic that
        // is not caught still fails the target.
        std::panic::set_hook(Box::new(|_| {}));
    },
    |data: &[u8]| bodies::read_las(data)
);
