//! The interface a benchmark harness drives: prepare a scene once, draw timed frames, read the
//! image back. [`MesaGl`], [`Lavapipe`] and [`TesseraGl`] implement it.

use std::error::Error;
use std::time::Duration;

use crate::lavapipe::{self, Lavapipe};
use crate::mesa::{self, MesaGl};
use crate::rgba::RgbaImage;
use crate::scene::TutorialScene;
use crate::tessera_gl::{self, TesseraError, TesseraGl};

/// A renderer of [`TutorialScene`]s.
pub trait SceneRenderer {
    /// A scene uploaded to this renderer at one framebuffer size.
    type Prepared<'a>
    where
        Self: 'a;
    /// What can go wrong.
    type Error: Error + Send + Sync + 'static;

    /// One line naming the renderer, its version and thread count.
    fn describe(&self) -> String;
    /// Uploads `scene` for a `width x height` framebuffer.
    fn prepare<'a>(
        &'a self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<Self::Prepared<'a>, Self::Error>;
    /// Draws one frame to completion and returns its wall time.
    fn draw_frame(&self, p: &mut Self::Prepared<'_>) -> Result<Duration, Self::Error>;
    /// Reads the last frame back, top row first.
    fn read_rgba(&self, p: &Self::Prepared<'_>) -> Result<RgbaImage, Self::Error>;
    /// Sets the `time` uniform for the following frames.
    fn set_time(p: &mut Self::Prepared<'_>, time: f32);
    /// The time spent building the program in `prepare` (the JIT may still run at first draw).
    fn build_time(p: &Self::Prepared<'_>) -> Duration;
    /// What the renderer says about its last frame beyond its time (Tessera: culling).
    fn note(_p: &Self::Prepared<'_>) -> Option<String> {
        None
    }
}

impl SceneRenderer for MesaGl {
    type Prepared<'a> = mesa::Prepared<'a>;
    type Error = mesa::MesaError;

    fn describe(&self) -> String {
        let i = self.info();
        format!(
            "{} | {} | {} | LP_NUM_THREADS={}",
            i.renderer,
            i.version,
            i.egl,
            self.threads()
        )
    }
    fn prepare<'a>(
        &'a self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<mesa::Prepared<'a>, mesa::MesaError> {
        MesaGl::prepare(self, scene, width, height)
    }
    fn draw_frame(&self, p: &mut mesa::Prepared<'_>) -> Result<Duration, mesa::MesaError> {
        MesaGl::draw_frame(self, p)
    }
    fn read_rgba(&self, p: &mesa::Prepared<'_>) -> Result<RgbaImage, mesa::MesaError> {
        MesaGl::read_rgba(self, p)
    }
    fn set_time(p: &mut mesa::Prepared<'_>, time: f32) {
        p.set_time(time);
    }
    fn build_time(p: &mesa::Prepared<'_>) -> Duration {
        p.build_time()
    }
}

impl SceneRenderer for Lavapipe {
    type Prepared<'a> = lavapipe::Prepared<'a>;
    type Error = lavapipe::VkError;

    fn describe(&self) -> String {
        let i = self.info();
        format!(
            "{} | {} | Vulkan {} | LP_NUM_THREADS={}",
            i.device_name,
            i.driver,
            i.api_version,
            self.threads()
        )
    }
    fn prepare<'a>(
        &'a self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<lavapipe::Prepared<'a>, lavapipe::VkError> {
        Lavapipe::prepare(self, scene, width, height)
    }
    fn draw_frame(&self, p: &mut lavapipe::Prepared<'_>) -> Result<Duration, lavapipe::VkError> {
        Lavapipe::draw_frame(self, p)
    }
    fn read_rgba(&self, p: &lavapipe::Prepared<'_>) -> Result<RgbaImage, lavapipe::VkError> {
        Lavapipe::read_rgba(self, p)
    }
    fn set_time(p: &mut lavapipe::Prepared<'_>, time: f32) {
        p.set_time(time);
    }
    fn build_time(p: &lavapipe::Prepared<'_>) -> Duration {
        p.build_time()
    }
}

impl SceneRenderer for TesseraGl {
    type Prepared<'a> = tessera_gl::Prepared;
    type Error = TesseraError;

    fn describe(&self) -> String {
        format!(
            "Tessera {} | Cranelift JIT | {} threads",
            env!("CARGO_PKG_VERSION"),
            self.threads()
        )
    }
    fn prepare(
        &self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<tessera_gl::Prepared, TesseraError> {
        TesseraGl::prepare(self, scene, width, height)
    }
    fn draw_frame(&self, p: &mut tessera_gl::Prepared) -> Result<Duration, TesseraError> {
        TesseraGl::draw_frame(self, p)
    }
    fn read_rgba(&self, p: &tessera_gl::Prepared) -> Result<RgbaImage, TesseraError> {
        Ok(TesseraGl::read_rgba(self, p))
    }
    fn set_time(p: &mut tessera_gl::Prepared, time: f32) {
        p.set_time(time);
    }
    fn build_time(p: &tessera_gl::Prepared) -> Duration {
        p.build_time()
    }
    fn note(p: &tessera_gl::Prepared) -> Option<String> {
        Some(format!("culling: {}", p.cull_report()))
    }
}
