//! Feeds arbitrary bytes through the whole front-end: the text is split at the first NUL
//! byte (or in the middle) into a vertex and a fragment shader, each compiled, then linked
//! (which optimises and validates the modules); a linked program's modules are printed as
//! IR text and parsed back. Any panic, stack overflow, hang or runaway allocation is a bug;
//! so is a linked module the validator rejects or whose text form does not parse.

#![no_main]

use libfuzzer_sys::fuzz_target;
use tessera_glsl::{compile, link, LinkOptions, Stage};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (vs, fs) = match text.find('\0') {
        Some(at) => (&text[..at], &text[at + 1..]),
        None => {
            let mut at = text.len() / 2;
            while !text.is_char_boundary(at) {
                at += 1;
            }
            (&text[..at], &text[at..])
        }
    };
    let vertex = compile(Stage::Vertex, &[vs]);
    let fragment = compile(Stage::Fragment, &[fs]);
    if !(vertex.ok && fragment.ok) {
        return;
    }
    if let Ok(program) = link(&[&vertex, &fragment], &LinkOptions::default()) {
        for module in [&program.vertex, &program.fragment] {
            assert!(tessera_glsl::valid::validate(module).is_ok(), "linker output invalid");
            let printed = module.to_string();
            assert!(
                tessera_glsl::text::parse_module(&printed).is_ok(),
                "IR text does not parse back:\n{printed}"
            );
        }
    }
});
