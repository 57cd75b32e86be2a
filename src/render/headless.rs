//! Offscreen rendering without a window: a wgpu device of its own (any adapter, Mesa's
//! lavapipe on machines without a GPU), the scene rendered into a [`RenderTarget`],
//! read back and written as PNG.

use super::camera::OrbitCamera;
use super::gpu::{RenderTarget, Renderer, COLOR_FORMAT, DEPTH_FORMAT};
use super::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Largest width or height accepted for an offscreen image, pixels.
pub const MAX_SIZE: u32 = 8192;

/// Why headless rendering failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No graphics adapter could be opened.
    #[error("no graphics adapter found ({0}); on Linux without a GPU install Mesa's software Vulkan driver: apt-get install mesa-vulkan-drivers libvulkan1")]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics adapter {adapter} refused a device: {reason}")]
    Device {
        /// Adapter name.
        adapter: String,
        /// The driver's message.
        reason: String,
    },
    /// The device reported an error while rendering (a validation error, lost device,
    /// out of memory): the frame is not delivered.
    #[error("the graphics adapter {adapter} failed while rendering: {reason}")]
    Failed {
        /// Adapter name.
        adapter: String,
        /// The driver's message.
        reason: String,
    },
    /// The image is larger than the adapter supports.
    #[error("image size {width}x{height} is larger than the graphics adapter supports ({max} pixels a side)")]
    TooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The adapter's limit.
        max: u32,
    },
    /// Reading the image back from the GPU failed.
    #[error("reading the image back from the GPU failed: {0}")]
    Readback(String),
    /// The PNG could not be written.
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// Frames that may be submitted and not yet read back.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// One frame's target and readback buffer.
struct Slot {
    size: [u32; 2],
    target: RenderTarget,
    readback: wgpu::Buffer,
    /// Bytes per row in `readback` (rows padded to 256 bytes).
    padded: u64,
    /// The submission whose readback is mapped or being mapped and not yet collected.
    in_flight: Option<wgpu::SubmissionIndex>,
    /// Counts the slot's submissions, so a [`Pending`] knows whether it was overtaken.
    generation: u64,
}

/// What [`Headless::set_backdrop`] rendered, and for which view.
struct Backdrop {
    camera: OrbitCamera,
    size: [u32; 2],
    target: RenderTarget,
}

/// A frame submitted with [`Headless::submit`], to be read back with
/// [`Headless::finish`].
#[must_use = "a submitted frame is read back with Headless::finish"]
pub struct Pending {
    slot: usize,
    generation: u64,
    size: [u32; 2],
    submission: wgpu::SubmissionIndex,
    mapped: std::sync::mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

/// A device for offscreen rendering, with a renderer for [`COLOR_FORMAT`] targets.
pub struct Headless {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter is (name, driver, backend).
    pub adapter: wgpu::AdapterInfo,
    max_size: u32,
    renderer: Renderer,
    /// The adapter can view a texture in a second format (not on GL).
    view_formats: bool,
    /// Targets and readback buffers, reused while the size stays (a film renders
    /// hundreds of frames of one size); two, so that one frame renders while the one
    /// before is read back ([`Headless::submit`]).
    slots: [Option<Slot>; FRAMES_IN_FLIGHT],
    /// The slot the next submission uses.
    next_slot: usize,
    /// A rendered backdrop that frames of its camera and size start from.
    backdrop: Option<Backdrop>,
    /// The first error the device reported outside an error scope (wgpu's default
    /// handler would panic): returned by the next render.
    errors: Arc<Mutex<Option<String>>>,
}

impl Headless {
    /// Opens the first adapter wgpu offers (honouring `WGPU_BACKEND` and friends),
    /// falling back to a software adapter, with 4× MSAA when the adapter supports it.
    pub fn new() -> Result<Headless, RenderError> {
        Self::with_instance(wgpu::InstanceDescriptor::new_without_display_handle_from_env(), 4)
    }

    /// As [`Headless::new`] with at most `samples` MSAA samples (1 = none: a CPU
    /// renderer draws a frame about 2.5× faster, what a film of hundreds of frames needs).
    pub fn with_samples(samples: u32) -> Result<Headless, RenderError> {
        Self::with_instance(wgpu::InstanceDescriptor::new_without_display_handle_from_env(), samples)
    }

    /// As [`Headless::new`], on the given backends only (e.g. `wgpu::Backends::GL`, to
    /// test the GL path whatever else the machine has).
    pub fn with_backends(backends: wgpu::Backends) -> Result<Headless, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = backends;
        Self::with_instance(desc, 4)
    }

    fn with_instance(desc: wgpu::InstanceDescriptor, max_samples: u32) -> Result<Headless, RenderError> {
        let instance = wgpu::Instance::new(desc);
        let request = |fallback: bool| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
                force_fallback_adapter: fallback,
                compatible_surface: None,
                apply_limit_buckets: false,
            }))
        };
        let adapter = request(false).or_else(|_| request(true)).map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let fmt_flags = adapter.get_texture_format_features(COLOR_FORMAT).flags;
        let depth_flags = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
        let samples = if max_samples >= 4 && fmt_flags.sample_count_supported(4) && depth_flags.sample_count_supported(4) { 4 } else { 1 };
        let limits = wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits());
        let max_size = limits.max_texture_dimension_2d;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("takt headless"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            experimental_features: Default::default(),
            memory_hints: wgpu::MemoryHints::MemoryUsage,
            trace: Default::default(),
        }))
        .map_err(|e| RenderError::Device { adapter: info.name.clone(), reason: e.to_string() })?;
        let errors = catch_device_errors(&device);
        let renderer = Renderer::new(&device, COLOR_FORMAT, samples);
        let view_formats = super::gpu::supports_view_formats(&adapter);
        Ok(Headless { device, queue, adapter: info, max_size, renderer, view_formats, slots: [None, None], next_slot: 0, backdrop: None, errors })
    }

    /// MSAA samples used.
    pub fn samples(&self) -> u32 {
        self.renderer.samples()
    }

    /// Renders `scene` seen by `camera` into an image of `size` pixels.
    pub fn render(&mut self, scene: &Scene, camera: &OrbitCamera, size: [u32; 2]) -> Result<image::RgbaImage, RenderError> {
        self.render_reusing(scene, camera, size, Vec::new())
    }

    /// As [`Headless::render`], the pixels written into `spare` (an earlier frame's
    /// buffer, whatever its content): a film of hundreds of frames then allocates (and
    /// page-faults in) no new 4 MB buffer per frame.
    pub fn render_reusing(&mut self, scene: &Scene, camera: &OrbitCamera, size: [u32; 2], spare: Vec<u8>) -> Result<image::RgbaImage, RenderError> {
        let pending = self.submit(scene, camera, size)?;
        self.finish(pending, spare)
    }

    /// Renders `scene` (what stays the same from frame to frame: the floor) seen by
    /// `camera` at `size` once and keeps colour and depth: every later frame of that
    /// camera and size starts from a copy of it instead of a cleared target, and draws
    /// only the rest (a CPU renderer saves the floor's fill every frame). Returns false,
    /// keeping no backdrop, where the device renders with MSAA (films render without)
    /// or on wgpu's GL backend (its depth copies left every later draw hidden behind the
    /// backdrop: frames came out as the bare floor).
    pub fn set_backdrop(&mut self, scene: &Scene, camera: &OrbitCamera, size: [u32; 2]) -> Result<bool, RenderError> {
        self.backdrop = None;
        if self.renderer.samples() != 1 || self.adapter.backend == wgpu::Backend::Gl {
            return Ok(false);
        }
        self.check_size(size)?;
        let target = RenderTarget::new(&self.device, COLOR_FORMAT, 1, size, self.view_formats);
        self.renderer.prepare(&self.device, &self.queue, scene, camera, size);
        let mut encoder = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("takt backdrop") });
        self.renderer.render_backdrop(&mut encoder, &target);
        let submission = self.queue.submit([encoder.finish()]);
        wait_for(&self.device, submission)?;
        self.take_error()?;
        self.backdrop = Some(Backdrop { camera: *camera, size, target });
        Ok(true)
    }

    /// Refuses an image larger than the adapter supports.
    fn check_size(&self, [width, height]: [u32; 2]) -> Result<(), RenderError> {
        if width > self.max_size || height > self.max_size {
            return Err(RenderError::TooLarge { width, height, max: self.max_size });
        }
        Ok(())
    }

    /// The first device error since the last call, as the error of this render.
    fn take_error(&self) -> Result<(), RenderError> {
        match self.errors.lock().ok().and_then(|mut e| e.take()) {
            Some(reason) => Err(RenderError::Failed { adapter: self.adapter.name.clone(), reason }),
            None => Ok(()),
        }
    }

    /// Whether frames seen by `camera` at `size` start from the backdrop (their scenes
    /// then leave out what it holds).
    pub fn has_backdrop(&self, camera: &OrbitCamera, size: [u32; 2]) -> bool {
        self.backdrop.as_ref().is_some_and(|b| b.camera == *camera && b.size == size)
    }

    /// Drops the backdrop: frames start from a cleared target again.
    pub fn clear_backdrop(&mut self) {
        self.backdrop = None;
    }

    /// Starts rendering `scene` seen by `camera` into an image of `size` pixels and
    /// returns without waiting: the frame is read back by [`Headless::finish`]. Up to
    /// [`FRAMES_IN_FLIGHT`] frames may be pending; the next one then renders (on a CPU
    /// renderer's threads) while the caller reads back and uses the one before. A
    /// further submission waits for the oldest and drops it (its `finish` fails).
    pub fn submit(&mut self, scene: &Scene, camera: &OrbitCamera, size: [u32; 2]) -> Result<Pending, RenderError> {
        self.check_size(size)?;
        let [width, height] = size;
        let index = self.next_slot;
        self.next_slot = (index + 1) % FRAMES_IN_FLIGHT;
        if let Some(slot) = &mut self.slots[index] {
            // A frame left uncollected: wait for it and release its mapping.
            if let Some(submission) = slot.in_flight.take() {
                wait_for(&self.device, submission)?;
                slot.readback.unmap();
            }
        }
        if self.slots[index].as_ref().is_none_or(|s| s.size != size) {
            // Rows of a texture-to-buffer copy are padded to 256 bytes.
            let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64;
            let padded = (width as u64 * 4).div_ceil(align) * align;
            let target = RenderTarget::new(&self.device, COLOR_FORMAT, self.renderer.samples(), size, self.view_formats);
            let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("takt readback"),
                size: padded * height as u64,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            let generation = self.slots[index].as_ref().map_or(0, |s| s.generation);
            self.slots[index] = Some(Slot { size, target, readback, padded, in_flight: None, generation });
        }
        let slot = self.slots[index].as_mut().expect("made above");
        self.renderer.prepare(&self.device, &self.queue, scene, camera, size);
        let mut encoder = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("takt headless") });
        match &self.backdrop {
            Some(b) if b.camera == *camera && b.size == size && slot.target.copy_from(&mut encoder, &b.target) => self.renderer.render_onto(&mut encoder, &slot.target),
            _ => self.renderer.render(&mut encoder, &slot.target),
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo { texture: &slot.target.texture, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect: wgpu::TextureAspect::All },
            wgpu::TexelCopyBufferInfo { buffer: &slot.readback, layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(slot.padded as u32), rows_per_image: Some(height) } },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        let submission = self.queue.submit([encoder.finish()]);
        let (tx, mapped) = std::sync::mpsc::channel();
        slot.readback.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        slot.in_flight = Some(submission.clone());
        slot.generation += 1;
        Ok(Pending { slot: index, generation: slot.generation, size, submission, mapped })
    }

    /// Waits for the frame `pending` and reads it back into `spare` (an earlier frame's
    /// buffer, whatever its content, or empty).
    pub fn finish(&mut self, pending: Pending, spare: Vec<u8>) -> Result<image::RgbaImage, RenderError> {
        let [width, height] = pending.size;
        let slot = match &mut self.slots[pending.slot] {
            Some(s) if s.generation == pending.generation && s.in_flight.is_some() => s,
            _ => return Err(RenderError::Readback("the frame was overtaken by later submissions before it was read back".into())),
        };
        wait_for(&self.device, pending.submission)?;
        pending.mapped.recv().map_err(|e| RenderError::Readback(e.to_string()))?.map_err(|e| RenderError::Readback(e.to_string()))?;
        slot.in_flight = None;
        let row = width as usize * 4;
        let mut pixels = spare;
        pixels.clear();
        pixels.reserve(row * height as usize);
        {
            let data = slot.readback.slice(..).get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
            for r in 0..height as usize {
                let start = r * slot.padded as usize;
                pixels.extend_from_slice(&data[start..start + row]);
            }
        }
        slot.readback.unmap();
        self.take_error()?;
        image::RgbaImage::from_raw(width, height, pixels).ok_or_else(|| RenderError::Readback("image buffer has the wrong length".into()))
    }
}

/// Blocks until `submission` has run on `device` (and its map callbacks have fired).
fn wait_for(device: &wgpu::Device, submission: wgpu::SubmissionIndex) -> Result<(), RenderError> {
    device.poll(wgpu::PollType::Wait { submission_index: Some(submission), timeout: None }).map(|_| ()).map_err(|e| RenderError::Readback(e.to_string()))
}

/// Installs a handler for `device`'s uncaptured errors that keeps the first one (instead
/// of wgpu's default, which panics); the caller reads and clears it.
pub fn catch_device_errors(device: &wgpu::Device) -> Arc<Mutex<Option<String>>> {
    let errors: Arc<Mutex<Option<String>>> = Arc::default();
    let sink = errors.clone();
    device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
        if let Ok(mut slot) = sink.lock() {
            slot.get_or_insert_with(|| e.to_string());
        }
    }));
    errors
}

/// Writes `img` as a PNG at `path` atomically (temporary file, then rename), so a
/// failed write leaves no partial file and an existing file untouched.
pub fn save_png(img: &image::RgbaImage, path: &Path) -> Result<(), RenderError> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).map_err(|e| RenderError::Write { path: path.to_path_buf(), source: std::io::Error::other(e.to_string()) })?;
    crate::atomic::write_replacing(path, &bytes, false).map_err(|source| RenderError::Write { path: path.to_path_buf(), source })
}

/// Parses an image size `WxH` (each 1..=[`MAX_SIZE`]).
pub fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("size '{s}' is not WIDTHxHEIGHT (e.g. 1920x1080)"))?;
    let dim = |v: &str, what: &str| -> Result<u32, String> {
        let n: u32 = v.trim().parse().map_err(|_| format!("size '{s}': {what} '{v}' is not a whole number"))?;
        if n == 0 || n > MAX_SIZE {
            return Err(format!("size '{s}': {what} must be 1 to {MAX_SIZE} pixels"));
        }
        Ok(n)
    };
    Ok([dim(w, "width")?, dim(h, "height")?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_reject() {
        assert_eq!(parse_size("1920x1080").unwrap(), [1920, 1080]);
        assert_eq!(parse_size("64X48").unwrap(), [64, 48]);
        for bad in ["0x0", "99999x99999", "100", "axb", "-5x10", "10x0"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }
}
