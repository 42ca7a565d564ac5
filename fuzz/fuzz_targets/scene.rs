//! Feeds arbitrary bytes to the scene-file loader (`tessera render`'s input): TOML parsing,
//! the schema and its checks, then, for a scene that loads, the mesh it describes. Any
//! panic, hang or runaway allocation is a bug: a bad scene is a `SceneError` naming the key.

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use tessera_scene::Scene;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(scene) = Scene::from_toml(Path::new("fuzz/scene.toml"), &text) {
        let _ = scene.build_mesh();
    }
});
