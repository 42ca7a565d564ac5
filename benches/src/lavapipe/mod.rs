//! Mesa's lavapipe (Vulkan on llvmpipe's rasterizer) as a second reference renderer.
//!
//! [`Lavapipe`] loads the Vulkan loader at run time (`ash`, `libvulkan.so.1`), picks the CPU
//! device whose name starts with `llvmpipe`, and draws the tutorial scenes with GLSL 450 ports of
//! the shaders (`spirv`), compiled to SPIR-V by `glslangValidator`. The GL state the GLSL 1.10
//! originals read from built-ins lives in one std140 uniform block holding the eye-space values
//! of [`TutorialScene::builtin_state`] (the same values Mesa's GL exposes, including its
//! `halfVector` rule), the two textures are combined image samplers (`LINEAR`, one level,
//! `REPEAT`).
//!
//! Matching GL's image: a negative-height viewport puts GL's lower-left origin at the bottom (the
//! colour image's row 0 is then the top row, as in the PNGs, and CCW-front culling stays the
//! same); clip-space depth is remapped with `z = (z + w)/2` in the vertex shader; the depth buffer
//! is `X8_D24_UNORM_PACK32` like GL's `DEPTH_COMPONENT24`; colour `R8G8B8A8_UNORM`, clear white,
//! depth `LESS`, back faces culled, no blending.
//!
//! Timing: [`Lavapipe::draw_frame`] submits the pre-recorded command buffer (render pass with
//! clear, draw) and waits for its fence. [`Prepared::build_time`] is shader-module and pipeline
//! creation; SPIR-V generation (an external `glslangValidator` process) is reported apart as
//! [`Prepared::spirv_time`].
//!
//! Threads follow `LP_NUM_THREADS` like llvmpipe's, with the same one-count-per-process rule
//! (shared with [`crate::mesa::MesaGl`]).

mod spirv;

use std::error::Error;
use std::ffi::CStr;
use std::fmt;
use std::marker::PhantomData;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use ash::vk;
use tessera_scene::format::Winding;

use crate::mesa::env::EnvLease;
use crate::rgba::RgbaImage;
use crate::scene::{SceneError, TutorialScene};
use spirv::Stage;

pub use spirv::ports_dir;

const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
const DEPTH_FORMAT: vk::Format = vk::Format::X8_D24_UNORM_PACK32;

/// What the Vulkan driver reports about itself.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeviceInfo {
    /// `VkPhysicalDeviceProperties::deviceName`, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub device_name: String,
    /// `driverName driverInfo` (Vulkan 1.2 driver properties), e.g. `llvmpipe Mesa 22.3.6 (LLVM 15.0.6)`.
    pub driver: String,
    /// The device's Vulkan version, `major.minor.patch`.
    pub api_version: String,
}

/// A Vulkan device on Mesa's lavapipe.
pub struct Lavapipe {
    _lease: EnvLease,
    threads: usize,
    /// Keeps the loader library loaded while the instance exists.
    _entry: ash::Entry,
    instance: ash::Instance,
    device: ash::Device,
    queue: vk::Queue,
    pool: vk::CommandPool,
    memory: vk::PhysicalDeviceMemoryProperties,
    max_side: u32,
    info: DeviceInfo,
    /// The command pool is used without locking, so a `Lavapipe` stays on one thread at a time.
    _not_sync: PhantomData<std::cell::Cell<()>>,
}

/// Turns a `VkResult` into [`VkError::Vk`] naming the call.
fn vk_call<T>(call: &'static str, r: Result<T, vk::Result>) -> Result<T, VkError> {
    r.map_err(|result| VkError::Vk { call, result })
}

impl Lavapipe {
    /// Starts lavapipe with `threads` rasterizer threads (`LP_NUM_THREADS`) on a Vulkan 1.1
    /// instance with a graphics queue.
    pub fn new(threads: usize) -> Result<Lavapipe, VkError> {
        let lease = EnvLease::acquire(threads).map_err(|active| VkError::ThreadCountConflict {
            active,
            requested: threads,
        })?;
        // SAFETY: loading libvulkan.so.1 runs its initialisers, which have no preconditions.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| VkError::LoaderMissing {
            reason: e.to_string(),
        })?;
        let app = vk::ApplicationInfo::default()
            .application_name(c"tessera-bench")
            .api_version(vk::API_VERSION_1_1);
        // SAFETY: the create info and the application info it points to live across the call.
        let instance = vk_call("vkCreateInstance", unsafe {
            entry.create_instance(
                &vk::InstanceCreateInfo::default().application_info(&app),
                None,
            )
        })?;
        Lavapipe::on_instance(lease, threads, entry, instance)
    }

    /// Everything after instance creation; on error the instance is destroyed.
    fn on_instance(
        lease: EnvLease,
        threads: usize,
        entry: ash::Entry,
        instance: ash::Instance,
    ) -> Result<Lavapipe, VkError> {
        let fail = |instance: ash::Instance, e: VkError| {
            // SAFETY: every object created from the instance is gone by the time `fail` runs.
            unsafe { instance.destroy_instance(None) };
            Err(e)
        };
        // SAFETY: the instance is valid.
        let devices = match unsafe { instance.enumerate_physical_devices() } {
            Ok(d) => d,
            Err(result) => {
                return fail(
                    instance,
                    VkError::Vk {
                        call: "vkEnumeratePhysicalDevices",
                        result,
                    },
                )
            }
        };
        let mut names = Vec::new();
        let mut chosen = None;
        for pd in devices {
            // SAFETY: `pd` was enumerated from this instance.
            let props = unsafe { instance.get_physical_device_properties(pd) };
            let name = props
                .device_name_as_c_str()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            if props.device_type == vk::PhysicalDeviceType::CPU
                && name.starts_with("llvmpipe")
                && chosen.is_none()
            {
                chosen = Some((pd, props, name.clone()));
            }
            names.push(name);
        }
        let Some((pd, props, device_name)) = chosen else {
            return fail(instance, VkError::NoLavapipe { devices: names });
        };
        // SAFETY: `pd` belongs to this instance.
        let families = unsafe { instance.get_physical_device_queue_family_properties(pd) };
        let Some(family) = families
            .iter()
            .position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS))
            .map(|f| f as u32)
        else {
            return fail(instance, VkError::NoGraphicsQueue);
        };
        let mut driver_props = vk::PhysicalDeviceDriverProperties::default();
        let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver_props);
        // SAFETY: `pd` belongs to this instance; lavapipe implements Vulkan 1.2's driver
        // properties, and an implementation that does not ignores the chained struct.
        unsafe { instance.get_physical_device_properties2(pd, &mut props2) };
        let driver = format!(
            "{} {}",
            driver_props
                .driver_name_as_c_str()
                .map(CStr::to_string_lossy)
                .unwrap_or_default(),
            driver_props
                .driver_info_as_c_str()
                .map(CStr::to_string_lossy)
                .unwrap_or_default()
        );
        let v = props.api_version;
        let info = DeviceInfo {
            device_name,
            driver,
            api_version: format!(
                "{}.{}.{}",
                vk::api_version_major(v),
                vk::api_version_minor(v),
                vk::api_version_patch(v)
            ),
        };
        for (format, features) in [
            (
                COLOR_FORMAT,
                vk::FormatFeatureFlags::COLOR_ATTACHMENT | vk::FormatFeatureFlags::TRANSFER_SRC,
            ),
            (
                COLOR_FORMAT,
                vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR,
            ),
            (
                DEPTH_FORMAT,
                vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT,
            ),
        ] {
            // SAFETY: `pd` belongs to this instance.
            let fp = unsafe { instance.get_physical_device_format_properties(pd, format) };
            if !fp.optimal_tiling_features.contains(features) {
                return fail(instance, VkError::FormatUnsupported { format });
            }
        }
        // SAFETY: `pd` belongs to this instance.
        let memory = unsafe { instance.get_physical_device_memory_properties(pd) };
        let priorities = [1.0];
        let queue_info = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family)
            .queue_priorities(&priorities)];
        // SAFETY: the create info and its queue array live across the call.
        let device = match unsafe {
            instance.create_device(
                pd,
                &vk::DeviceCreateInfo::default().queue_create_infos(&queue_info),
                None,
            )
        } {
            Ok(d) => d,
            Err(result) => {
                return fail(
                    instance,
                    VkError::Vk {
                        call: "vkCreateDevice",
                        result,
                    },
                )
            }
        };
        // SAFETY: the device was created with one queue of this family.
        let queue = unsafe { device.get_device_queue(family, 0) };
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: valid device and create info.
        let pool = match unsafe { device.create_command_pool(&pool_info, None) } {
            Ok(p) => p,
            Err(result) => {
                // SAFETY: nothing else was created from the device.
                unsafe { device.destroy_device(None) };
                return fail(
                    instance,
                    VkError::Vk {
                        call: "vkCreateCommandPool",
                        result,
                    },
                );
            }
        };
        let limits = props.limits;
        let max_side = limits
            .max_framebuffer_width
            .min(limits.max_framebuffer_height)
            .min(limits.max_image_dimension2_d)
            .min(limits.max_viewport_dimensions[0])
            .min(limits.max_viewport_dimensions[1]);
        Ok(Lavapipe {
            _lease: lease,
            threads,
            _entry: entry,
            instance,
            device,
            queue,
            pool,
            memory,
            max_side,
            info,
            _not_sync: PhantomData,
        })
    }

    /// The device's identification.
    pub fn info(&self) -> &DeviceInfo {
        &self.info
    }

    /// The rasterizer thread count this renderer was started with.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Uploads `scene` and builds its pipeline for a `width x height` target; the shader ports
    /// are read from [`ports_dir`].
    pub fn prepare(
        &self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<Prepared<'_>, VkError> {
        if width == 0 || height == 0 || width > self.max_side || height > self.max_side {
            return Err(VkError::BadSize {
                width,
                height,
                max: self.max_side,
            });
        }
        let mesh = scene.build_mesh()?;
        let ports = ports_dir();
        let spirv_start = Instant::now();
        let (vs_path, vs) = spirv::port_source(&ports, &scene.vertex_shader, Stage::Vertex)?;
        let (fs_path, fs) = spirv::port_source(&ports, &scene.fragment_shader, Stage::Fragment)?;
        let vs = spirv::compile(&vs, Stage::Vertex, &vs_path)?;
        let fs = spirv::compile(&fs, Stage::Fragment, &fs_path)?;
        let spirv_time = spirv_start.elapsed();

        let state = scene.builtin_state(width, height);
        let mut p = Prepared {
            owner: self,
            objects: Vec::new(),
            size: (width, height),
            render_pass: vk::RenderPass::null(),
            framebuffer: vk::Framebuffer::null(),
            pipeline: vk::Pipeline::null(),
            layout: vk::PipelineLayout::null(),
            set: vk::DescriptorSet::null(),
            vertex_buffer: vk::Buffer::null(),
            offsets: [0; 4],
            index_offset: 0,
            index_count: u32::try_from(mesh.indices.len()).map_err(|_| VkError::BadArgument {
                what: "index count exceeds 2^32 - 1",
            })?,
            color_image: vk::Image::null(),
            state_map: std::ptr::null_mut(),
            command: vk::CommandBuffer::null(),
            fence: vk::Fence::null(),
            time: scene.uniforms.time,
            build_time: Duration::ZERO,
            spirv_time,
        };

        // Vertex arrays (positions, normals, texcoords, colours) then indices, one buffer.
        let arrays: [&[u8]; 5] = [
            as_bytes(mesh.positions.as_flattened()),
            as_bytes(mesh.normals.as_flattened()),
            as_bytes(mesh.texcoords.as_flattened()),
            as_bytes(mesh.colors.as_flattened()),
            as_bytes(&mesh.indices),
        ];
        let mut data = Vec::new();
        for (k, a) in arrays.iter().enumerate() {
            if k < 4 {
                p.offsets[k] = data.len() as u64;
            } else {
                p.index_offset = data.len() as u64;
            }
            data.extend_from_slice(a);
        }
        let usage = vk::BufferUsageFlags::VERTEX_BUFFER | vk::BufferUsageFlags::INDEX_BUFFER;
        let (vb, vb_mem) = p.host_buffer(data.len() as u64, usage)?;
        p.vertex_buffer = vb;
        p.write_memory(vb_mem, 0, &data)?;

        let (state_buffer, state_mem) = p.host_buffer(
            spirv::STATE_SIZE as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
        )?;
        p.state_map = p.map(state_mem)?;
        p.write_state(&spirv::pack_state(&state, &scene.uniforms, p.time));

        let mut views = Vec::new();
        for image in &scene.textures {
            views.push(p.texture(image.width, image.height, &image.rgba)?);
        }
        let sampler_info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::LINEAR)
            .min_filter(vk::Filter::LINEAR)
            .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
            .address_mode_u(vk::SamplerAddressMode::REPEAT)
            .address_mode_v(vk::SamplerAddressMode::REPEAT)
            .address_mode_w(vk::SamplerAddressMode::REPEAT)
            .min_lod(0.0)
            .max_lod(0.0);
        let sampler = p.create("vkCreateSampler", Object::Sampler, |d| {
            // SAFETY: valid device and create info.
            unsafe { d.create_sampler(&sampler_info, None) }
        })?;

        p.targets()?;
        p.descriptors(state_buffer, sampler, [views[0], views[1]])?;

        let build_start = Instant::now();
        p.pipeline(&vs, &fs, front_face(scene.front_face))?;
        p.build_time = build_start.elapsed();
        p.record(scene.clear_color)?;
        Ok(p)
    }

    /// Draws one frame of `p` (render pass with clear, draw; waits for the fence) and returns its
    /// wall time.
    pub fn draw_frame(&self, p: &mut Prepared<'_>) -> Result<Duration, VkError> {
        if !std::ptr::eq(p.owner, self) {
            return Err(VkError::ForeignPrepared);
        }
        p.write_time();
        let d = &self.device;
        let commands = [p.command];
        let submit = [vk::SubmitInfo::default().command_buffers(&commands)];
        let start = Instant::now();
        // SAFETY: the fence and command buffer belong to `p`; the previous submission finished
        // (every submission is waited for), so both may be reused.
        unsafe {
            vk_call("vkResetFences", d.reset_fences(&[p.fence]))?;
            vk_call(
                "vkQueueSubmit",
                d.queue_submit(self.queue, &submit, p.fence),
            )?;
            vk_call(
                "vkWaitForFences",
                d.wait_for_fences(&[p.fence], true, u64::MAX),
            )?;
        }
        Ok(start.elapsed())
    }

    /// Copies the colour image of `p` to host memory; row 0 is the top row.
    pub fn read_rgba(&self, p: &Prepared<'_>) -> Result<RgbaImage, VkError> {
        if !std::ptr::eq(p.owner, self) {
            return Err(VkError::ForeignPrepared);
        }
        let (w, h) = p.size;
        let size = u64::from(w) * u64::from(h) * 4;
        let mut scratch = Scratch {
            owner: self,
            objects: Vec::new(),
        };
        let (buffer, memory) = scratch.host_buffer(size, vk::BufferUsageFlags::TRANSFER_DST)?;
        let region = vk::BufferImageCopy::default()
            .image_subresource(color_layers())
            .image_extent(vk::Extent3D {
                width: w,
                height: h,
                depth: 1,
            });
        let image = p.color_image;
        self.one_shot(|d, cmd| {
            // SAFETY: the image is in TRANSFER_SRC_OPTIMAL (the render pass's final layout) and
            // the buffer holds w*h*4 bytes.
            unsafe {
                d.cmd_copy_image_to_buffer(
                    cmd,
                    image,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    buffer,
                    &[region],
                )
            }
        })?;
        let map = scratch.map(memory)?;
        // SAFETY: the mapping covers `size` bytes of host-coherent memory the copy has finished
        // writing (one_shot waited for its fence).
        let bytes = unsafe { std::slice::from_raw_parts(map.cast::<u8>(), size as usize) }.to_vec();
        Ok(RgbaImage {
            width: w,
            height: h,
            data: bytes,
        })
    }

    /// Records commands with `record`, submits them and waits.
    fn one_shot(
        &self,
        record: impl FnOnce(&ash::Device, vk::CommandBuffer),
    ) -> Result<(), VkError> {
        let d = &self.device;
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(self.pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: valid device and pool; the pool is used from this thread only (`Lavapipe` is
        // not `Sync`).
        let cmd = vk_call("vkAllocateCommandBuffers", unsafe {
            d.allocate_command_buffers(&alloc)
        })?[0];
        // SAFETY: valid device and create info.
        let fence = match unsafe { d.create_fence(&vk::FenceCreateInfo::default(), None) } {
            Ok(f) => f,
            Err(result) => {
                // SAFETY: the command buffer was never submitted.
                unsafe { d.free_command_buffers(self.pool, &[cmd]) };
                return Err(VkError::Vk {
                    call: "vkCreateFence",
                    result,
                });
            }
        };
        let commands = [cmd];
        let submit = [vk::SubmitInfo::default().command_buffers(&commands)];
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the command buffer is fresh; it is recorded, submitted once and waited for
        // before it and the fence are freed below.
        let result = unsafe {
            (|| {
                vk_call("vkBeginCommandBuffer", d.begin_command_buffer(cmd, &begin))?;
                record(d, cmd);
                vk_call("vkEndCommandBuffer", d.end_command_buffer(cmd))?;
                vk_call("vkQueueSubmit", d.queue_submit(self.queue, &submit, fence))?;
                vk_call(
                    "vkWaitForFences",
                    d.wait_for_fences(&[fence], true, u64::MAX),
                )
            })()
        };
        // SAFETY: the submission (if any) completed or failed; waiting for idle covers the case
        // where the wait itself failed, so nothing uses the objects any more.
        unsafe {
            if result.is_err() {
                let _ = d.queue_wait_idle(self.queue);
            }
            d.destroy_fence(fence, None);
            d.free_command_buffers(self.pool, &[cmd]);
        }
        result
    }

    fn memory_type(&self, bits: u32, flags: vk::MemoryPropertyFlags) -> Result<u32, VkError> {
        (0..self.memory.memory_type_count)
            .find(|&i| {
                bits & (1 << i) != 0
                    && self.memory.memory_types[i as usize]
                        .property_flags
                        .contains(flags)
            })
            .ok_or(VkError::NoMemoryType { flags })
    }
}

impl Drop for Lavapipe {
    fn drop(&mut self) {
        // SAFETY: every Prepared borrowed `self` and is gone, so the device is idle apart from
        // nothing; the pool, device and instance are destroyed children first.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_command_pool(self.pool, None);
            self.device.destroy_device(None);
            self.instance.destroy_instance(None);
        }
    }
}

fn as_bytes<T: Copy>(data: &[T]) -> &[u8] {
    // SAFETY: only f32 and u32 slices are passed: plain data without padding, so every byte is
    // initialized; the length is the slice's size in bytes.
    unsafe { std::slice::from_raw_parts(data.as_ptr().cast::<u8>(), std::mem::size_of_val(data)) }
}

fn color_layers() -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers::default()
        .aspect_mask(vk::ImageAspectFlags::COLOR)
        .layer_count(1)
}

/// A Vulkan object owned by a [`Prepared`] (or a [`Scratch`]), destroyed in reverse order.
#[derive(Clone, Copy, Debug)]
enum Object {
    Buffer(vk::Buffer),
    Memory(vk::DeviceMemory),
    Image(vk::Image),
    View(vk::ImageView),
    Sampler(vk::Sampler),
    RenderPass(vk::RenderPass),
    Framebuffer(vk::Framebuffer),
    SetLayout(vk::DescriptorSetLayout),
    DescriptorPool(vk::DescriptorPool),
    PipelineLayout(vk::PipelineLayout),
    Pipeline(vk::Pipeline),
    Shader(vk::ShaderModule),
    Fence(vk::Fence),
    Command(vk::CommandBuffer),
}

/// Creation and destruction of owned objects, shared by [`Prepared`] and [`Scratch`].
trait Owner<'a> {
    fn lvp(&self) -> &'a Lavapipe;
    fn objects(&mut self) -> &mut Vec<Object>;

    /// Runs a create call and records the object for destruction.
    fn create<T: Copy>(
        &mut self,
        call: &'static str,
        wrap: fn(T) -> Object,
        f: impl FnOnce(&ash::Device) -> Result<T, vk::Result>,
    ) -> Result<T, VkError> {
        let handle = vk_call(call, f(&self.lvp().device))?;
        self.objects().push(wrap(handle));
        Ok(handle)
    }

    /// Allocates memory for `req` with `flags` and records it.
    fn allocate(
        &mut self,
        req: vk::MemoryRequirements,
        flags: vk::MemoryPropertyFlags,
    ) -> Result<vk::DeviceMemory, VkError> {
        let index = self.lvp().memory_type(req.memory_type_bits, flags)?;
        let info = vk::MemoryAllocateInfo::default()
            .allocation_size(req.size)
            .memory_type_index(index);
        self.create("vkAllocateMemory", Object::Memory, |d| {
            // SAFETY: valid device; the type index comes from this device's memory properties.
            unsafe { d.allocate_memory(&info, None) }
        })
    }

    /// A buffer bound to fresh host-visible, coherent memory.
    fn host_buffer(
        &mut self,
        size: u64,
        usage: vk::BufferUsageFlags,
    ) -> Result<(vk::Buffer, vk::DeviceMemory), VkError> {
        let info = vk::BufferCreateInfo::default()
            .size(size.max(1))
            .usage(usage);
        let buffer = self.create("vkCreateBuffer", Object::Buffer, |d| {
            // SAFETY: valid device and create info.
            unsafe { d.create_buffer(&info, None) }
        })?;
        let d = &self.lvp().device;
        // SAFETY: the buffer belongs to this device.
        let req = unsafe { d.get_buffer_memory_requirements(buffer) };
        let host = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let memory = self.allocate(req, host)?;
        // SAFETY: fresh buffer and memory of this device; the memory satisfies the requirements.
        vk_call("vkBindBufferMemory", unsafe {
            d.bind_buffer_memory(buffer, memory, 0)
        })?;
        Ok((buffer, memory))
    }

    /// Maps the whole of `memory` (unmapped when it is freed).
    fn map(&mut self, memory: vk::DeviceMemory) -> Result<*mut std::ffi::c_void, VkError> {
        // SAFETY: host-visible memory of this device, not mapped yet.
        vk_call("vkMapMemory", unsafe {
            self.lvp()
                .device
                .map_memory(memory, 0, vk::WHOLE_SIZE, vk::MemoryMapFlags::empty())
        })
    }

    /// Copies `bytes` into host-coherent `memory` at `offset`.
    fn write_memory(
        &mut self,
        memory: vk::DeviceMemory,
        offset: usize,
        bytes: &[u8],
    ) -> Result<(), VkError> {
        let map = self.map(memory)?;
        // SAFETY: the memory was allocated for at least offset + len bytes by the caller and is
        // not in use by the device; it is unmapped right after.
        unsafe {
            std::ptr::copy_nonoverlapping(
                bytes.as_ptr(),
                map.cast::<u8>().add(offset),
                bytes.len(),
            );
            self.lvp().device.unmap_memory(memory);
        }
        Ok(())
    }
}

/// Short-lived objects of one operation (the readback buffer), destroyed on drop.
struct Scratch<'a> {
    owner: &'a Lavapipe,
    objects: Vec<Object>,
}

impl<'a> Owner<'a> for Scratch<'a> {
    fn lvp(&self) -> &'a Lavapipe {
        self.owner
    }
    fn objects(&mut self) -> &mut Vec<Object> {
        &mut self.objects
    }
}

impl Drop for Scratch<'_> {
    fn drop(&mut self) {
        destroy(&self.owner.device, self.owner.pool, &self.objects);
    }
}

/// Destroys `objects` in reverse creation order, after the device has finished with them.
fn destroy(d: &ash::Device, pool: vk::CommandPool, objects: &[Object]) {
    // SAFETY: waiting for idle guarantees no submitted work still uses the objects; each one
    // was created from `d` (command buffers from `pool`) and is destroyed once.
    unsafe {
        let _ = d.device_wait_idle();
        for object in objects.iter().rev() {
            match *object {
                Object::Buffer(b) => d.destroy_buffer(b, None),
                Object::Memory(m) => d.free_memory(m, None),
                Object::Image(i) => d.destroy_image(i, None),
                Object::View(v) => d.destroy_image_view(v, None),
                Object::Sampler(s) => d.destroy_sampler(s, None),
                Object::RenderPass(r) => d.destroy_render_pass(r, None),
                Object::Framebuffer(f) => d.destroy_framebuffer(f, None),
                Object::SetLayout(l) => d.destroy_descriptor_set_layout(l, None),
                Object::DescriptorPool(p) => d.destroy_descriptor_pool(p, None),
                Object::PipelineLayout(l) => d.destroy_pipeline_layout(l, None),
                Object::Pipeline(p) => d.destroy_pipeline(p, None),
                Object::Shader(s) => d.destroy_shader_module(s, None),
                Object::Fence(f) => d.destroy_fence(f, None),
                Object::Command(c) => d.free_command_buffers(pool, &[c]),
            }
        }
    }
}

/// A scene uploaded to [`Lavapipe`] with its pipeline and recorded frame; destroyed on drop.
pub struct Prepared<'a> {
    owner: &'a Lavapipe,
    objects: Vec<Object>,
    size: (u32, u32),
    render_pass: vk::RenderPass,
    framebuffer: vk::Framebuffer,
    pipeline: vk::Pipeline,
    layout: vk::PipelineLayout,
    set: vk::DescriptorSet,
    vertex_buffer: vk::Buffer,
    /// Byte offsets of positions, normals, texcoords, colours in `vertex_buffer`.
    offsets: [u64; 4],
    index_offset: u64,
    index_count: u32,
    color_image: vk::Image,
    /// Persistent mapping of the `GlState` uniform buffer.
    state_map: *mut std::ffi::c_void,
    command: vk::CommandBuffer,
    fence: vk::Fence,
    time: f32,
    build_time: Duration,
    spirv_time: Duration,
}

impl<'a> Owner<'a> for Prepared<'a> {
    fn lvp(&self) -> &'a Lavapipe {
        self.owner
    }
    fn objects(&mut self) -> &mut Vec<Object> {
        &mut self.objects
    }
}

impl Drop for Prepared<'_> {
    fn drop(&mut self) {
        destroy(&self.owner.device, self.owner.pool, &self.objects);
    }
}

impl Prepared<'_> {
    /// Sets the `time` uniform for the following frames.
    pub fn set_time(&mut self, time: f32) {
        self.time = time;
    }

    /// Wall time of shader-module and pipeline creation.
    pub fn build_time(&self) -> Duration {
        self.build_time
    }

    /// Wall time of generating the SPIR-V (two `glslangValidator` runs).
    pub fn spirv_time(&self) -> Duration {
        self.spirv_time
    }

    /// Framebuffer size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    fn write_state(&mut self, block: &[u8; spirv::STATE_SIZE]) {
        // SAFETY: `state_map` maps the whole uniform buffer (STATE_SIZE bytes, host-coherent),
        // which the device does not read now: every submission is waited for.
        unsafe {
            std::ptr::copy_nonoverlapping(block.as_ptr(), self.state_map.cast::<u8>(), block.len())
        };
    }

    fn write_time(&mut self) {
        let bytes = self.time.to_ne_bytes();
        // SAFETY: as in `write_state`; TIME_OFFSET + 4 <= STATE_SIZE.
        unsafe {
            std::ptr::copy_nonoverlapping(
                bytes.as_ptr(),
                self.state_map.cast::<u8>().add(spirv::TIME_OFFSET),
                4,
            )
        };
    }

    /// A device-local 2D image of `format`, with memory bound, and a view of it.
    fn image(
        &mut self,
        (w, h): (u32, u32),
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
    ) -> Result<(vk::Image, vk::ImageView), VkError> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width: w,
                height: h,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        let image = self.create("vkCreateImage", Object::Image, |d| {
            // SAFETY: valid device and create info; the format supports the usage (checked in
            // `Lavapipe::new`).
            unsafe { d.create_image(&info, None) }
        })?;
        let owner = self.owner;
        let d = &owner.device;
        // SAFETY: the image belongs to this device.
        let req = unsafe { d.get_image_memory_requirements(image) };
        let memory = self.allocate(req, vk::MemoryPropertyFlags::DEVICE_LOCAL)?;
        // SAFETY: fresh image and memory of this device meeting the requirements.
        vk_call("vkBindImageMemory", unsafe {
            d.bind_image_memory(image, memory, 0)
        })?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(image)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(
                vk::ImageSubresourceRange::default()
                    .aspect_mask(aspect)
                    .level_count(1)
                    .layer_count(1),
            );
        let view = self.create("vkCreateImageView", Object::View, |d| {
            // SAFETY: the image is bound to memory and the view matches its format and range.
            unsafe { d.create_image_view(&view_info, None) }
        })?;
        Ok((image, view))
    }

    /// A sampled RGBA8 texture holding `rgba` (row 0 first), in SHADER_READ_ONLY_OPTIMAL.
    fn texture(&mut self, w: u32, h: u32, rgba: &[u8]) -> Result<vk::ImageView, VkError> {
        if rgba.len() != w as usize * h as usize * 4 {
            return Err(VkError::BadArgument {
                what: "texture data size does not match its extent",
            });
        }
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let (image, view) = self.image((w, h), COLOR_FORMAT, usage, vk::ImageAspectFlags::COLOR)?;
        let mut staging = Scratch {
            owner: self.owner,
            objects: Vec::new(),
        };
        let (buffer, memory) =
            staging.host_buffer(rgba.len() as u64, vk::BufferUsageFlags::TRANSFER_SRC)?;
        staging.write_memory(memory, 0, rgba)?;
        let range = vk::ImageSubresourceRange::default()
            .aspect_mask(vk::ImageAspectFlags::COLOR)
            .level_count(1)
            .layer_count(1);
        let to_dst = vk::ImageMemoryBarrier::default()
            .image(image)
            .subresource_range(range)
            .old_layout(vk::ImageLayout::UNDEFINED)
            .new_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .dst_access_mask(vk::AccessFlags::TRANSFER_WRITE);
        let to_read = vk::ImageMemoryBarrier::default()
            .image(image)
            .subresource_range(range)
            .old_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .new_layout(vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
            .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
            .dst_access_mask(vk::AccessFlags::SHADER_READ);
        let region = vk::BufferImageCopy::default()
            .image_subresource(color_layers())
            .image_extent(vk::Extent3D {
                width: w,
                height: h,
                depth: 1,
            });
        self.owner.one_shot(|d, cmd| {
            // SAFETY: the barriers move the fresh image to TRANSFER_DST, the copy reads w*h*4
            // bytes of the staging buffer, the second barrier makes it readable by shaders.
            unsafe {
                d.cmd_pipeline_barrier(
                    cmd,
                    vk::PipelineStageFlags::TOP_OF_PIPE,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::DependencyFlags::empty(),
                    &[],
                    &[],
                    &[to_dst],
                );
                d.cmd_copy_buffer_to_image(
                    cmd,
                    buffer,
                    image,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                );
                d.cmd_pipeline_barrier(
                    cmd,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::PipelineStageFlags::FRAGMENT_SHADER,
                    vk::DependencyFlags::empty(),
                    &[],
                    &[],
                    &[to_read],
                );
            }
        })?;
        Ok(view)
    }

    /// Colour and depth images, render pass and framebuffer.
    fn targets(&mut self) -> Result<(), VkError> {
        let color_usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
        let (color, color_view) = self.image(
            self.size,
            COLOR_FORMAT,
            color_usage,
            vk::ImageAspectFlags::COLOR,
        )?;
        self.color_image = color;
        let (_, depth_view) = self.image(
            self.size,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
        )?;
        let attachments = [
            vk::AttachmentDescription::default()
                .format(COLOR_FORMAT)
                .samples(vk::SampleCountFlags::TYPE_1)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::STORE)
                .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
                .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
                .initial_layout(vk::ImageLayout::UNDEFINED)
                .final_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL),
            vk::AttachmentDescription::default()
                .format(DEPTH_FORMAT)
                .samples(vk::SampleCountFlags::TYPE_1)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
                .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
                .initial_layout(vk::ImageLayout::UNDEFINED)
                .final_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL),
        ];
        let color_ref = [vk::AttachmentReference {
            attachment: 0,
            layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        }];
        let depth_ref = vk::AttachmentReference {
            attachment: 1,
            layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        };
        let subpass = [vk::SubpassDescription::default()
            .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
            .color_attachments(&color_ref)
            .depth_stencil_attachment(&depth_ref)];
        // The copy of the colour image after the pass (readback) waits for the pass's writes.
        let deps = [vk::SubpassDependency::default()
            .src_subpass(0)
            .dst_subpass(vk::SUBPASS_EXTERNAL)
            .src_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)
            .dst_stage_mask(vk::PipelineStageFlags::TRANSFER)
            .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE)
            .dst_access_mask(vk::AccessFlags::TRANSFER_READ)];
        let info = vk::RenderPassCreateInfo::default()
            .attachments(&attachments)
            .subpasses(&subpass)
            .dependencies(&deps);
        self.render_pass = self.create("vkCreateRenderPass", Object::RenderPass, |d| {
            // SAFETY: valid device; the create info and its arrays live across the call.
            unsafe { d.create_render_pass(&info, None) }
        })?;
        let views = [color_view, depth_view];
        let fb = vk::FramebufferCreateInfo::default()
            .render_pass(self.render_pass)
            .attachments(&views)
            .width(self.size.0)
            .height(self.size.1)
            .layers(1);
        self.framebuffer = self.create("vkCreateFramebuffer", Object::Framebuffer, |d| {
            // SAFETY: the views match the render pass's attachments and the extent.
            unsafe { d.create_framebuffer(&fb, None) }
        })?;
        Ok(())
    }

    /// Descriptor set layout, pool and set: the state block and the two textures.
    fn descriptors(
        &mut self,
        state: vk::Buffer,
        sampler: vk::Sampler,
        views: [vk::ImageView; 2],
    ) -> Result<(), VkError> {
        let bindings = [
            vk::DescriptorSetLayoutBinding::default()
                .binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT),
            vk::DescriptorSetLayoutBinding::default()
                .binding(1)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::FRAGMENT),
            vk::DescriptorSetLayoutBinding::default()
                .binding(2)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::FRAGMENT),
        ];
        let layout_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        let set_layout = self.create("vkCreateDescriptorSetLayout", Object::SetLayout, |d| {
            // SAFETY: valid device and create info.
            unsafe { d.create_descriptor_set_layout(&layout_info, None) }
        })?;
        let sizes = [
            vk::DescriptorPoolSize {
                ty: vk::DescriptorType::UNIFORM_BUFFER,
                descriptor_count: 1,
            },
            vk::DescriptorPoolSize {
                ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                descriptor_count: 2,
            },
        ];
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        let pool = self.create("vkCreateDescriptorPool", Object::DescriptorPool, |d| {
            // SAFETY: valid device and create info.
            unsafe { d.create_descriptor_pool(&pool_info, None) }
        })?;
        let layouts = [set_layout];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        let owner = self.owner;
        let d = &owner.device;
        // SAFETY: the pool has room for exactly this set; sets go with their pool.
        self.set = vk_call("vkAllocateDescriptorSets", unsafe {
            d.allocate_descriptor_sets(&alloc)
        })?[0];
        let buffer_info = [vk::DescriptorBufferInfo {
            buffer: state,
            offset: 0,
            range: spirv::STATE_SIZE as u64,
        }];
        let image_info = views.map(|view| {
            [vk::DescriptorImageInfo {
                sampler,
                image_view: view,
                image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            }]
        });
        let writes = [
            vk::WriteDescriptorSet::default()
                .dst_set(self.set)
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&buffer_info),
            vk::WriteDescriptorSet::default()
                .dst_set(self.set)
                .dst_binding(1)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .image_info(&image_info[0]),
            vk::WriteDescriptorSet::default()
                .dst_set(self.set)
                .dst_binding(2)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .image_info(&image_info[1]),
        ];
        // SAFETY: the set is not in use; buffer, views and sampler are alive and match the
        // layout's binding types.
        unsafe { d.update_descriptor_sets(&writes, &[]) };
        let pl_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&layouts);
        self.layout = self.create("vkCreatePipelineLayout", Object::PipelineLayout, |d| {
            // SAFETY: valid device and create info.
            unsafe { d.create_pipeline_layout(&pl_info, None) }
        })?;
        Ok(())
    }

    /// Shader modules and the graphics pipeline with GL's fixed state.
    fn pipeline(
        &mut self,
        vs: &[u32],
        fs: &[u32],
        front_face: vk::FrontFace,
    ) -> Result<(), VkError> {
        let mut module = |code: &[u32]| {
            let info = vk::ShaderModuleCreateInfo::default().code(code);
            self.create("vkCreateShaderModule", Object::Shader, |d| {
                // SAFETY: `code` is SPIR-V produced by glslangValidator for Vulkan 1.1.
                unsafe { d.create_shader_module(&info, None) }
            })
        };
        let (vs, fs) = (module(vs)?, module(fs)?);
        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(vs)
                .name(c"main"),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(fs)
                .name(c"main"),
        ];
        let formats = [
            (12, vk::Format::R32G32B32_SFLOAT),
            (12, vk::Format::R32G32B32_SFLOAT),
            (8, vk::Format::R32G32_SFLOAT),
            (16, vk::Format::R32G32B32A32_SFLOAT),
        ];
        let bindings: Vec<_> = (0..4)
            .map(|k| vk::VertexInputBindingDescription {
                binding: k,
                stride: formats[k as usize].0,
                input_rate: vk::VertexInputRate::VERTEX,
            })
            .collect();
        let attributes: Vec<_> = (0..4)
            .map(|k| vk::VertexInputAttributeDescription {
                location: k,
                binding: k,
                format: formats[k as usize].1,
                offset: 0,
            })
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&bindings)
            .vertex_attribute_descriptions(&attributes);
        let assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
            .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let (w, h) = (self.size.0 as f32, self.size.1 as f32);
        // Negative height: GL's origin at the bottom-left; row 0 of the image is the top row.
        let viewports = [vk::Viewport {
            x: 0.0,
            y: h,
            width: w,
            height: -h,
            min_depth: 0.0,
            max_depth: 1.0,
        }];
        let scissors = [vk::Rect2D {
            offset: vk::Offset2D { x: 0, y: 0 },
            extent: vk::Extent2D {
                width: self.size.0,
                height: self.size.1,
            },
        }];
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewports(&viewports)
            .scissors(&scissors);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(vk::CullModeFlags::BACK)
            .front_face(front_face)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(true)
            .depth_compare_op(vk::CompareOp::LESS);
        let blend_attachments = [vk::PipelineColorBlendAttachmentState::default()
            .color_write_mask(vk::ColorComponentFlags::RGBA)];
        let blend =
            vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let info = [vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .layout(self.layout)
            .render_pass(self.render_pass)
            .subpass(0)];
        self.pipeline = self.create("vkCreateGraphicsPipelines", Object::Pipeline, |d| {
            // SAFETY: every state struct and array referenced by the create info lives across
            // the call; modules, layout and render pass are alive.
            unsafe { d.create_graphics_pipelines(vk::PipelineCache::null(), &info, None) }
                .map(|p| p[0])
                .map_err(|(_, e)| e)
        })?;
        Ok(())
    }

    /// The frame's command buffer (clear to `clear_color` and depth 1, draw) and its fence.
    fn record(&mut self, clear_color: [f32; 4]) -> Result<(), VkError> {
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(self.owner.pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        self.command = self.create("vkAllocateCommandBuffers", Object::Command, |d| {
            // SAFETY: valid device and pool.
            unsafe { d.allocate_command_buffers(&alloc) }.map(|c| c[0])
        })?;
        self.fence = self.create("vkCreateFence", Object::Fence, |d| {
            // SAFETY: valid device and create info.
            unsafe { d.create_fence(&vk::FenceCreateInfo::default(), None) }
        })?;
        let clear = [
            vk::ClearValue {
                color: vk::ClearColorValue {
                    float32: clear_color,
                },
            },
            vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            },
        ];
        let begin = vk::RenderPassBeginInfo::default()
            .render_pass(self.render_pass)
            .framebuffer(self.framebuffer)
            .render_area(vk::Rect2D {
                offset: vk::Offset2D { x: 0, y: 0 },
                extent: vk::Extent2D {
                    width: self.size.0,
                    height: self.size.1,
                },
            })
            .clear_values(&clear);
        let owner = self.owner;
        let d = &owner.device;
        let cmd = self.command;
        let buffers = [self.vertex_buffer; 4];
        // SAFETY: the command buffer is fresh; every object it references is owned by `self` and
        // outlives it (destroyed together, in reverse order, after the device is idle).
        unsafe {
            vk_call(
                "vkBeginCommandBuffer",
                d.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default()),
            )?;
            d.cmd_begin_render_pass(cmd, &begin, vk::SubpassContents::INLINE);
            d.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            d.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.layout,
                0,
                &[self.set],
                &[],
            );
            d.cmd_bind_vertex_buffers(cmd, 0, &buffers, &self.offsets);
            d.cmd_bind_index_buffer(
                cmd,
                self.vertex_buffer,
                self.index_offset,
                vk::IndexType::UINT32,
            );
            d.cmd_draw_indexed(cmd, self.index_count, 1, 0, 0, 0);
            d.cmd_end_render_pass(cmd);
            vk_call("vkEndCommandBuffer", d.end_command_buffer(cmd))?;
        }
        Ok(())
    }
}

/// Why lavapipe could not render.
#[derive(Debug)]
pub enum VkError {
    /// `libvulkan.so.1` could not be loaded.
    LoaderMissing {
        /// The loader's message.
        reason: String,
    },
    /// No llvmpipe CPU device among the Vulkan devices.
    NoLavapipe {
        /// The device names found.
        devices: Vec<String>,
    },
    /// The device has no graphics queue.
    NoGraphicsQueue,
    /// A format lacks a feature the renderer needs.
    FormatUnsupported {
        /// The format.
        format: vk::Format,
    },
    /// No memory type has the needed properties.
    NoMemoryType {
        /// The properties asked for.
        flags: vk::MemoryPropertyFlags,
    },
    /// A Vulkan call failed.
    Vk {
        /// The call.
        call: &'static str,
        /// Its result.
        result: vk::Result,
    },
    /// A helper program is not installed.
    ToolMissing {
        /// The program.
        tool: &'static str,
        /// The Debian package providing it.
        package: &'static str,
        /// Why it could not be run.
        reason: String,
    },
    /// A shader port did not compile to SPIR-V.
    Compile {
        /// The port's file.
        path: PathBuf,
        /// `glslangValidator`'s output.
        log: String,
    },
    /// No Vulkan port exists for a scene's shader.
    NoPort {
        /// The port looked for.
        path: PathBuf,
    },
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        err: std::io::Error,
    },
    /// An argument was rejected before reaching Vulkan.
    BadArgument {
        /// Why.
        what: &'static str,
    },
    /// The framebuffer size is zero or beyond the device's limit.
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The device's limit per side.
        max: u32,
    },
    /// Another Mesa renderer of this process runs with a different `LP_NUM_THREADS`.
    ThreadCountConflict {
        /// The count in force.
        active: usize,
        /// The count asked for.
        requested: usize,
    },
    /// A [`Prepared`] was passed to another renderer than its own.
    ForeignPrepared,
    /// The scene's files could not be read, or its mesh could not be built.
    Scene(SceneError),
}

impl fmt::Display for VkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const INSTALL: &str = "apt-get install libvulkan1 mesa-vulkan-drivers";
        match self {
            VkError::LoaderMissing { reason } => write!(f, "cannot load the Vulkan loader ({reason}); install it: {INSTALL}"),
            VkError::NoLavapipe { devices } => write!(f, "no lavapipe device (found: {}); install it: {INSTALL}", if devices.is_empty() { "none".to_owned() } else { devices.join(", ") }),
            VkError::NoGraphicsQueue => write!(f, "the lavapipe device has no graphics queue"),
            VkError::FormatUnsupported { format } => write!(f, "lavapipe does not support {format:?} for this use"),
            VkError::NoMemoryType { flags } => write!(f, "no Vulkan memory type with {flags:?}"),
            VkError::Vk { call, result } => write!(f, "{call} failed: {result:?}"),
            VkError::ToolMissing { tool, package, reason } => write!(f, "cannot run {tool} ({reason}); install it: apt-get install {package}"),
            VkError::Compile { path, log } => write!(f, "{}: SPIR-V compile failed:\n{}", path.display(), log.trim_end()),
            VkError::NoPort { path } => write!(f, "no Vulkan port of the shader: {} is missing", path.display()),
            VkError::Io { path, err } => write!(f, "{}: {err}", path.display()),
            VkError::BadArgument { what } => write!(f, "{what}"),
            VkError::BadSize { width, height, max } => write!(f, "framebuffer {width}x{height}: each side must be 1..={max}"),
            VkError::ThreadCountConflict { active, requested } => write!(f, "Mesa already runs with LP_NUM_THREADS={active} in this process; {requested} threads need a separate process (or dropping every Mesa renderer first)"),
            VkError::ForeignPrepared => write!(f, "a Prepared scene was used with another renderer than its own"),
            VkError::Scene(e) => e.fmt(f),
        }
    }
}

impl Error for VkError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        match self {
            VkError::Io { err, .. } => Some(err),
            VkError::Scene(e) => Some(e),
            _ => None,
        }
    }
}

/// GL's `glFrontFace` for the pipeline: the negative-height viewport keeps GL's winding, so
/// counter-clockwise stays counter-clockwise.
fn front_face(w: Winding) -> vk::FrontFace {
    match w {
        Winding::Ccw => vk::FrontFace::COUNTER_CLOCKWISE,
        Winding::Cw => vk::FrontFace::CLOCKWISE,
    }
}

impl From<SceneError> for VkError {
    fn from(e: SceneError) -> Self {
        VkError::Scene(e)
    }
}

#[cfg(test)]
mod tests {
    use std::process::Command;

    use super::*;
    use crate::mesa::env::test_lock as lock;
    use crate::mesa::MesaGl;
    use crate::rgba;
    use crate::scene::TutorialSet;

    /// The renderer, or `None` (with a note) where lavapipe or glslangValidator is not installed:
    /// `.ci/run` installs only the GL side of Mesa.
    fn lavapipe() -> Option<Lavapipe> {
        let missing = |e: &VkError| {
            eprintln!("skipped: {e}");
            None
        };
        if let Err(err) = Command::new("glslangValidator").arg("--version").output() {
            return missing(&VkError::ToolMissing {
                tool: "glslangValidator",
                package: "glslang-tools",
                reason: err.to_string(),
            });
        }
        match Lavapipe::new(2) {
            Ok(l) => Some(l),
            Err(e @ (VkError::LoaderMissing { .. } | VkError::NoLavapipe { .. })) => missing(&e),
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn lavapipe_matches_llvmpipe_within_one_lsb() {
        let _guard = lock();
        let Some(lvp) = lavapipe() else { return };
        let gl = MesaGl::new(2).unwrap();
        let set = TutorialSet::load(&TutorialSet::default_dir()).unwrap();
        // Vertex colours above 1 (dirlight2's specular), per-pixel spot, two textures with the
        // reversed smoothstep, and the time uniform.
        for name in ["dirlight2", "spotlight_pixel", "multitex_glow", "wave"] {
            let scene = set.scene(name).unwrap();
            let mut p = gl.prepare(scene, 160, 120).unwrap();
            gl.draw_frame(&mut p).unwrap();
            let want = gl.read_rgba(&p).unwrap();
            let mut q = lvp.prepare(scene, 160, 120).unwrap();
            lvp.draw_frame(&mut q).unwrap();
            let got = lvp.read_rgba(&q).unwrap();
            let d = rgba::compare(&got, &want).unwrap();
            assert!(d.over_2 == 0 && d.over_1 <= 8, "{name}: {d:?}");
            // Coverage is the same: the white background matches pixel for pixel.
            let white =
                |img: &RgbaImage| img.data.chunks_exact(4).filter(|p| *p == [255; 4]).count();
            assert_eq!(white(&got), white(&want), "{name}");
        }
    }

    #[test]
    fn frames_redraw_with_the_new_time() {
        let _guard = lock();
        let Some(lvp) = lavapipe() else { return };
        let set = TutorialSet::load(&TutorialSet::default_dir()).unwrap();
        let mut p = lvp.prepare(set.scene("wave").unwrap(), 64, 64).unwrap();
        lvp.draw_frame(&mut p).unwrap();
        let at_100 = lvp.read_rgba(&p).unwrap();
        // sin(5x + t/100): t = 100 + 100*pi/2 shifts the wave by a quarter period.
        p.set_time(257.08);
        lvp.draw_frame(&mut p).unwrap();
        assert_ne!(lvp.read_rgba(&p).unwrap(), at_100);
        p.set_time(100.0);
        lvp.draw_frame(&mut p).unwrap();
        assert_eq!(lvp.read_rgba(&p).unwrap(), at_100);
    }

    /// `pack_state` puts every member where glslang's std140 reflection of the prelude says it
    /// is (an independent account of the layout).
    #[test]
    fn state_block_layout_matches_glslang_reflection() {
        let _guard = lock();
        if lavapipe().is_none() {
            return;
        }
        let members: [(&str, &str); 23] = [
            ("ModelViewMatrix", "gl.ModelViewMatrix[0]"),
            ("ProjectionMatrix", "gl.ProjectionMatrix[0]"),
            (
                "ModelViewProjectionMatrix",
                "gl.ModelViewProjectionMatrix[0]",
            ),
            ("NormalMatrix", "vec4(gl.NormalMatrix[0], 0)"),
            ("LightSource0.ambient", "gl.LightSource0.ambient"),
            ("LightSource0.diffuse", "gl.LightSource0.diffuse"),
            ("LightSource0.specular", "gl.LightSource0.specular"),
            ("LightSource0.position", "gl.LightSource0.position"),
            ("LightSource0.halfVector", "gl.LightSource0.halfVector"),
            (
                "LightSource0.spotDirection",
                "vec4(gl.LightSource0.spotDirection, 0)",
            ),
            (
                "LightSource0.spotExponent",
                "vec4(gl.LightSource0.spotExponent)",
            ),
            (
                "LightSource0.spotCutoff",
                "vec4(gl.LightSource0.spotCutoff)",
            ),
            (
                "LightSource0.spotCosCutoff",
                "vec4(gl.LightSource0.spotCosCutoff)",
            ),
            (
                "LightSource0.constantAttenuation",
                "vec4(gl.LightSource0.constantAttenuation)",
            ),
            (
                "LightSource0.linearAttenuation",
                "vec4(gl.LightSource0.linearAttenuation)",
            ),
            (
                "LightSource0.quadraticAttenuation",
                "vec4(gl.LightSource0.quadraticAttenuation)",
            ),
            ("FrontMaterial.emission", "gl.FrontMaterial.emission"),
            ("FrontMaterial.ambient", "gl.FrontMaterial.ambient"),
            ("FrontMaterial.diffuse", "gl.FrontMaterial.diffuse"),
            ("FrontMaterial.specular", "gl.FrontMaterial.specular"),
            (
                "FrontMaterial.shininess",
                "vec4(gl.FrontMaterial.shininess)",
            ),
            ("LightModel.ambient", "gl.LightModel.ambient"),
            ("time", "vec4(gl.lightDir, gl.time)"),
        ];
        let body: Vec<String> = members
            .iter()
            .map(|(_, e)| format!("\tFragColor += {e};\n"))
            .collect();
        let src = format!(
            "{}{}void main()\n{{\n\tFragColor = vec4(0);\n{}}}\n",
            spirv::PRELUDE,
            spirv::FRAGMENT_PRELUDE,
            body.concat()
        );
        let dir = std::env::temp_dir().join(format!("tessera-lvp-layout-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("layout.frag");
        std::fs::write(&path, src).unwrap();
        let out = Command::new("glslangValidator")
            .args(["-V", "-q", "-o"])
            .arg(dir.join("layout.spv"))
            .arg(&path)
            .output()
            .unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{text}");
        let offset = |member: &str| -> usize {
            let key = format!("GlState.{member}: offset ");
            let line = text
                .lines()
                .find(|l| l.starts_with(&key))
                .unwrap_or_else(|| panic!("{member} not in\n{text}"));
            line[key.len()..]
                .split(',')
                .next()
                .unwrap()
                .parse()
                .unwrap()
        };
        let block = text.lines().find(|l| l.starts_with("GlState: ")).unwrap();
        assert!(
            block.contains(&format!("size {}", spirv::STATE_SIZE)),
            "{block}"
        );

        let set = TutorialSet::load(&TutorialSet::default_dir()).unwrap();
        let scene = set.scene("spotlight_pixel").unwrap();
        let s = scene.builtin_state(300, 200);
        let packed = spirv::pack_state(&s, &scene.uniforms, 42.5);
        let at = |o: usize| f32::from_ne_bytes(packed[o..o + 4].try_into().unwrap());
        let expect: [(&str, &[f32]); 23] = [
            ("ModelViewMatrix", &s.modelview),
            ("ProjectionMatrix", &s.projection),
            ("ModelViewProjectionMatrix", &s.mvp.unwrap()),
            ("NormalMatrix", &s.normal_matrix[..3]),
            ("LightSource0.ambient", &s.light_ambient),
            ("LightSource0.diffuse", &s.light_diffuse),
            ("LightSource0.specular", &s.light_specular),
            ("LightSource0.position", &s.light_position),
            ("LightSource0.halfVector", &s.light_half_vector),
            ("LightSource0.spotDirection", &s.light_spot_direction),
            ("LightSource0.spotExponent", &[s.light_spot_exponent]),
            ("LightSource0.spotCutoff", &[s.light_spot_cutoff]),
            ("LightSource0.spotCosCutoff", &[s.light_spot_cos_cutoff]),
            (
                "LightSource0.constantAttenuation",
                &s.light_attenuation[..1],
            ),
            ("LightSource0.linearAttenuation", &s.light_attenuation[1..2]),
            (
                "LightSource0.quadraticAttenuation",
                &s.light_attenuation[2..],
            ),
            ("FrontMaterial.emission", &s.material_emission),
            ("FrontMaterial.ambient", &s.material_ambient),
            ("FrontMaterial.diffuse", &s.material_diffuse),
            ("FrontMaterial.specular", &s.material_specular),
            ("FrontMaterial.shininess", &[s.material_shininess]),
            ("LightModel.ambient", &s.light_model_ambient),
            ("time", &[42.5]),
        ];
        for (member, values) in expect {
            let o = offset(member);
            for (k, v) in values.iter().enumerate() {
                assert_eq!(at(o + 4 * k), *v, "{member}[{k}] at offset {o}");
            }
        }
        // The normal matrix's later columns sit at the std140 stride of 16 bytes.
        assert_eq!(at(offset("NormalMatrix") + 32), s.normal_matrix[6]);
        assert_eq!(at(offset("lightDir")), scene.uniforms.light_dir[0]);
        assert_eq!(spirv::TIME_OFFSET, offset("time"));
    }
}
