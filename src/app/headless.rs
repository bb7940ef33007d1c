//! The wgpu setup for rendering without a window (tests, golden images).

/// Rendering without a window: the GL backend (Mesa's llvmpipe on machines
/// without a GPU) unless `WGPU_BACKEND` names another, because GL and Vulkan
/// rasterise a few pixels differently and golden images must be byte-stable.
pub fn headless_wgpu_setup() -> egui_wgpu::WgpuSetup {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::GL);
    egui_wgpu::WgpuSetup::CreateNew(setup)
}
