//! Every enumerant in `src/gl.rs` has the value the Khronos headers give it (checked against
//! the system's `GL/gl.h` and `GL/glext.h`; the names with an `_ARB`/`_EXT` suffix there are
//! matched too). Skipped, with a message, where the headers are not installed.

use std::collections::HashMap;

fn header_values() -> Option<HashMap<String, u64>> {
    let mut values = HashMap::new();
    for path in ["/usr/include/GL/gl.h", "/usr/include/GL/glext.h"] {
        let text = std::fs::read_to_string(path).ok()?;
        for line in text.lines() {
            let mut words = line.split_whitespace();
            if words.next() != Some("#define") {
                continue;
            }
            let (Some(name), Some(value)) = (words.next(), words.next()) else {
                continue;
            };
            let v = match value.strip_prefix("0x") {
                Some(hex) => u64::from_str_radix(hex, 16).ok(),
                None => value.parse().ok(),
            };
            if let (true, Some(v)) = (name.starts_with("GL_"), v) {
                values.entry(name.to_string()).or_insert(v);
            }
        }
    }
    Some(values)
}

#[test]
fn enumerants_match_the_khronos_headers() {
    let Some(headers) = header_values() else {
        println!("GL headers not installed: skipped");
        return;
    };
    let source = include_str!("../src/gl.rs");
    let mut checked = 0;
    for line in source.lines() {
        let Some(rest) = line.strip_prefix("pub const ") else {
            continue;
        };
        let Some((name, rest)) = rest.split_once(": GLenum = ") else {
            continue;
        };
        let value = rest.trim_end_matches(';');
        let ours = match value.strip_prefix("0x") {
            Some(hex) => u64::from_str_radix(hex, 16).expect("hex"),
            None => value.parse().expect("decimal"),
        };
        // The names Rust cannot spell as GL does.
        let name = match name {
            "TWO_BYTES" => "2_BYTES",
            "THREE_BYTES" => "3_BYTES",
            "FOUR_BYTES" => "4_BYTES",
            "TWO_D" => "2D",
            "THREE_D" => "3D",
            "THREE_D_COLOR" => "3D_COLOR",
            "THREE_D_COLOR_TEXTURE" => "3D_COLOR_TEXTURE",
            "FOUR_D_COLOR_TEXTURE" => "4D_COLOR_TEXTURE",
            n => n,
        };
        let theirs = ["", "_ARB", "_EXT"]
            .iter()
            .find_map(|sfx| headers.get(&format!("GL_{name}{sfx}")))
            .unwrap_or_else(|| panic!("GL_{name} is not in the headers"));
        assert_eq!(ours, *theirs, "GL_{name}");
        checked += 1;
    }
    assert!(checked > 400, "only {checked} enumerants found");
}
