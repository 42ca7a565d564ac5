//! Feeds arbitrary bytes to the `.shader_test` parser of the piglit runner, as `tessera run`
//! reads a file: the `[require]` section alone first (a test whose requirements are unmet
//! is skipped even if the rest is malformed), then the whole file. Any panic, stack
//! overflow, hang or runaway allocation is a bug: malformed input is a `ParseError`.

#![no_main]

use libfuzzer_sys::fuzz_target;
use tessera_piglit::shader_test::{parse, parse_require};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = parse_require(&text);
    let _ = parse(&text);
});
