//! Feeds arbitrary bytes to the GLSL front-end's first stage: lossy UTF-8, split into one to
//! three source strings (the first byte chooses the split), through `parse`. Any panic,
//! stack overflow, hang or runaway allocation is a bug.

#![no_main]

use libfuzzer_sys::fuzz_target;
use tessera_glsl::diag::Diagnostics;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let parts = usize::from(selector % 3) + 1;
    let mut cuts = vec![0];
    for i in 1..parts {
        let mut at = (text.len() * i / parts).max(cuts[cuts.len() - 1]);
        while !text.is_char_boundary(at) {
            at += 1;
        }
        cuts.push(at);
    }
    cuts.push(text.len());
    let sources: Vec<&str> = cuts.windows(2).map(|w| &text[w[0]..w[1]]).collect();
    let mut diags = Diagnostics::default();
    let ast = tessera_glsl::parse::parse(&sources, &mut diags);
    // Rendering walks every diagnostic and span; printing walks the whole tree.
    let _ = diags.render();
    let _ = tessera_glsl::parse::print::print(&ast);
});
