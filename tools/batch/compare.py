"""EXR comparison for the report: rendertool-compare's errors, pixel identity and a perceptual metric.

RMSE, relative MSE and the largest absolute difference come from build/release/app/rendertool-compare
(the same code as the image tests), so the report and the tests never disagree about an error. The
perceptual figure is SSIM (Wang et al. 2004, scikit-image's structural_similarity, Debian's
python3-skimage) on both images tone-mapped as rendertool's --preview PNG is: Khronos PBR Neutral, then
the sRGB curve, so it judges what a person looking at the previews would see; 1 is identical.
"""
import json
import subprocess

import numpy as np

from . import exr

# Khronos PBR Neutral's constants (the specification's F90, start of compression Ks, desaturation Kd).
_F90 = 0.04
_START_COMPRESSION = 0.8 - _F90
_DESATURATION = 0.15


def tone_map(rgb):
    """Linear RGB (..., 3) to display sRGB in [0, 1] through PBR Neutral, as app --preview does."""
    c = np.where(np.isfinite(rgb), np.maximum(rgb, 0.0), 0.0).astype(np.float64)
    x = c.min(axis=-1, keepdims=True)
    offset = np.where(x <= 2 * _F90, x - x * x / (4 * _F90), _F90)
    c = c - offset
    peak = c.max(axis=-1, keepdims=True)
    d = 1.0 - _START_COMPRESSION
    new_peak = 1.0 - d * d / (peak + d - _START_COMPRESSION)
    g = 1.0 / (_DESATURATION * (peak - new_peak) + 1.0)
    compressed = c * (new_peak / np.maximum(peak, 1e-30)) * g + new_peak * (1.0 - g)
    c = np.where(peak <= _START_COMPRESSION, c, compressed)
    srgb = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(np.maximum(c, 0.0), 1 / 2.4) - 0.055)
    return np.clip(srgb, 0.0, 1.0)


def ssim(a, b):
    """SSIM of two exr.Image beauty layers after tone mapping (channels averaged)."""
    from skimage.metrics import structural_similarity

    x, y = tone_map(a.rgb()), tone_map(b.rgb())
    if x.shape != y.shape:
        raise ValueError(f"the images differ in size ({a.width}x{a.height} and {b.width}x{b.height})")
    side = min(x.shape[0], x.shape[1])
    window = min(7, side if side % 2 else side - 1)  # SSIM's 7x7 window, or the largest odd one that fits
    if window < 3:
        raise ValueError(f"{a.width}x{a.height} is too small for SSIM (a 3x3 window at least)")
    return float(structural_similarity(x, y, channel_axis=-1, data_range=1.0, win_size=window))


def rendertool_compare(result, reference, compare_binary):
    out = subprocess.run([str(compare_binary), str(result), str(reference), "--json"], capture_output=True,
                         text=True, timeout=300)
    if out.returncode != 0:
        raise RuntimeError(f"rendertool-compare {result} {reference} failed: {out.stderr.strip()}")
    return json.loads(out.stdout)


def compare(result, reference, compare_binary):
    """{identical, rmse, relative_mse, max_abs, ssim} of RESULT against REFERENCE (EXR paths)."""
    a, b = exr.read(result), exr.read(reference)
    figures = rendertool_compare(result, reference, compare_binary)
    return {"identical": exr.pixel_hash(a) == exr.pixel_hash(b), "rmse": figures["rmse"],
            "relative_mse": figures["relative_mse"], "max_abs": figures["max_abs"], "ssim": ssim(a, b)}
