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
    /// The last frame's target and readback buffer, reused while the size stays (a film
    /// renders hundreds of frames of one size).
    frame: Option<([u32; 2], RenderTarget, wgpu::Buffer)>,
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
        Ok(Headless { device, queue, adapter: info, max_size, renderer, view_formats, frame: None, errors })
    }

    /// MSAA samples used.
    pub fn samples(&self) -> u32 {
        self.renderer.samples()
    }

    /// Renders `scene` seen by `camera` into an image of `size` pixels.
    pub fn render(&mut self, scene: &Scene, camera: &OrbitCamera, size: [u32; 2]) -> Result<image::RgbaImage, RenderError> {
        let [width, height] = size;
        if width > self.max_size || height > self.max_size {
            return Err(RenderError::TooLarge { width, height, max: self.max_size });
        }
        // Rows of a texture-to-buffer copy are padded to 256 bytes.
        let row = width as u64 * 4;
        let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64;
        let (target, readback) = match &mut self.frame {
            Some((s, t, b)) if *s == size => (&*t, &*b),
            slot => {
                let target = RenderTarget::new(&self.device, COLOR_FORMAT, self.renderer.samples(), size, self.view_formats);
                let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("takt readback"),
                    size: padded * height as u64,
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                });
                let (_, t, b) = slot.insert((size, target, readback));
                (&*t, &*b)
            }
        };
        self.renderer.prepare(&self.device, &self.queue, scene, camera, size);
        let mut encoder = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("takt headless") });
        self.renderer.render(&mut encoder, target);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo { texture: &target.texture, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect: wgpu::TextureAspect::All },
            wgpu::TexelCopyBufferInfo { buffer: readback, layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded as u32), rows_per_image: Some(height) } },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        self.queue.submit([encoder.finish()]);
        let slice = readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv().map_err(|e| RenderError::Readback(e.to_string()))?.map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((row * height as u64) as usize);
        {
            let data = slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
            for r in 0..height as usize {
                let start = r * padded as usize;
                pixels.extend_from_slice(&data[start..start + row as usize]);
            }
        }
        readback.unmap();
        if let Some(reason) = self.errors.lock().ok().and_then(|mut e| e.take()) {
            return Err(RenderError::Failed { adapter: self.adapter.name.clone(), reason });
        }
        image::RgbaImage::from_raw(width, height, pixels).ok_or_else(|| RenderError::Readback("image buffer has the wrong length".into()))
    }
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
