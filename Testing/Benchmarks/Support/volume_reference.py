"""The double-precision reference of a volume rendering in a render view, independent of every
renderer it judges (ours and ParaView's): the emission-absorption integral along the ray through
each pixel centre of a VTK perspective camera, of the trilinearly interpolated volume classified by
the continuous colour and opacity maps, composited front to back over black in numpy float64 at a
fine, fixed step.

Conventions, as ParaView's volume mappers use them:
- the volume spans its outer voxel centres (vtkImageData bounds);
- opacity o of the piecewise function is that of a segment of `unit_distance` mm, so the extinction
  is -ln(1 - o) / unit_distance per mm; beyond its points the function keeps its end values;
- the colour map is evaluated on a table of 4096 entries over its range (clamped beyond it);
- a pixel (i, j), j from the bottom, looks along the ray through its centre.

Samples lie at the middles of the steps (the midpoint rule: on a smooth density its error falls as
h^2, Testing/Python/test_volume_reference.py). `convergence` also renders at 2 h: the change bounds
the reference's own error at h, for a benchmark to print beside the errors it measures.
"""
import numpy as np


def pixel_rays(position, focal_point, view_up, view_angle, width, height):
    """Unit directions (height, width, 3) of the rays through the pixel centres, row 0 at the
    bottom, of a VTK perspective camera (vertical view angle in degrees, window centre 0)."""
    position = np.asarray(position, float)
    forward = np.asarray(focal_point, float) - position
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, np.asarray(view_up, float))
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    half = np.tan(np.radians(view_angle) / 2.0)
    x = (2.0 * (np.arange(width) + 0.5) / width - 1.0) * half * width / height
    y = (2.0 * (np.arange(height) + 0.5) / height - 1.0) * half
    d = forward[None, None, :] + x[None, :, None] * right[None, None, :] + y[:, None, None] * up[None, None, :]
    return d / np.linalg.norm(d, axis=2, keepdims=True)


def _box_interval(position, directions, low, high):
    """Entry and exit distances of each ray through the box [low, high] (nan where it misses)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = 1.0 / directions
        t0 = (low[None, :] - position[None, :]) * inverse
        t1 = (high[None, :] - position[None, :]) * inverse
    near = np.nanmax(np.minimum(t0, t1), axis=1)
    far = np.nanmin(np.maximum(t0, t1), axis=1)
    near = np.maximum(near, 0.0)
    miss = ~(far > near)
    near[miss] = np.nan
    far[miss] = np.nan
    return near, far


def _trilinear(volume, index):
    """volume (z, y, x) float64 at continuous indices (n, 3) in (x, y, z) order, all inside."""
    nz, ny, nx = volume.shape
    f = np.floor(index).astype(np.int64)
    f[:, 0] = np.clip(f[:, 0], 0, nx - 2)
    f[:, 1] = np.clip(f[:, 1], 0, ny - 2)
    f[:, 2] = np.clip(f[:, 2], 0, nz - 2)
    t = index - f
    flat = volume.ravel()
    base = (f[:, 2] * ny + f[:, 1]) * nx + f[:, 0]
    result = np.zeros(len(index))
    for dz in (0, 1):
        wz = t[:, 2] if dz else 1.0 - t[:, 2]
        for dy in (0, 1):
            wy = t[:, 1] if dy else 1.0 - t[:, 1]
            for dx in (0, 1):
                wx = t[:, 0] if dx else 1.0 - t[:, 0]
                result += wz * wy * wx * flat[base + (dz * ny + dy) * nx + dx]
    return result


def render(volume, spacing, origin, camera, size, colour_table, colour_range, opacity_points,
           unit_distance, step, chunk=1 << 21):
    """RGB (height, width, 3) float64 over black: `volume` (z, y, x) on an axis-aligned grid of
    `spacing` and `origin` (x, y, z); camera = (position, focal point, view up, view angle);
    colour_table (n, 3) over colour_range; opacity_points (x0, o0, x1, o1, ...) of the piecewise
    function; `step` mm along each ray."""
    width, height = size
    volume = np.asarray(volume, np.float64)
    spacing = np.asarray(spacing, float)
    origin = np.asarray(origin, float)
    nz, ny, nx = volume.shape
    low = origin
    high = origin + spacing * (np.array([nx, ny, nz]) - 1)
    position = np.asarray(camera[0], float)
    directions = pixel_rays(*camera, width, height).reshape(-1, 3)
    near, far = _box_interval(position, directions, low, high)
    xs = np.asarray(opacity_points[0::2], float)
    os_ = np.asarray(opacity_points[1::2], float)
    table = np.asarray(colour_table, float)
    entries = len(table)
    image = np.zeros((width * height, 3))
    hit = np.nonzero(np.isfinite(near))[0]
    counts = np.ceil((far[hit] - near[hit]) / step).astype(np.int64)
    transmittance = np.ones(len(hit))
    colour = np.zeros((len(hit), 3))
    # March all rays together, sample k of each at near + (k + 1/2) step, in chunks of rays.
    order = np.argsort(-counts)
    starts = np.arange(0, len(order), max(1, chunk // max(1, counts.max())))
    for s in starts:
        rays = order[s:s + max(1, chunk // max(1, counts.max()))]
        n = counts[rays].max()
        ts = near[hit[rays]][:, None] + (np.arange(n)[None, :] + 0.5) * step
        inside = ts < far[hit[rays]][:, None]
        points = position[None, None, :] + ts[:, :, None] * directions[hit[rays]][:, None, :]
        index = ((points - low[None, None, :]) / spacing[None, None, :]).reshape(-1, 3)
        index = np.clip(index, 0.0, np.array([nx, ny, nz]) - 1.0)
        values = _trilinear(volume, index).reshape(len(rays), n)
        opacity = np.clip(np.interp(values, xs, os_), 0.0, 1.0 - 1e-12)
        extinction = -np.log1p(-opacity) / unit_distance
        alpha = np.where(inside, -np.expm1(-extinction * step), 0.0)
        e = np.clip((values - colour_range[0]) / (colour_range[1] - colour_range[0]) * (entries - 1),
                    0.0, entries - 1.0)
        e0 = np.minimum(np.floor(e).astype(np.int64), entries - 2)
        f = (e - e0)[:, :, None]
        rgb = (1.0 - f) * table[e0] + f * table[e0 + 1]
        # Front to back: T before each sample is the product of (1 - alpha) in front of it.
        through = np.cumprod(1.0 - alpha, axis=1)
        before = np.concatenate([np.ones((len(rays), 1)), through[:, :-1]], axis=1)
        colour[rays] = (before[:, :, None] * alpha[:, :, None] * rgb).sum(axis=1)
        transmittance[rays] = through[:, -1]
    image[hit] = colour
    return image.reshape(height, width, 3)


def convergence(volume, spacing, origin, camera, size, colour_table, colour_range, opacity_points,
                unit_distance, step):
    """(reference at `step`, RMS over pixels of its largest channel difference from the reference
    at 2 step: about the reference's own error, the rectangle rule's error being linear in h)."""
    fine = render(volume, spacing, origin, camera, size, colour_table, colour_range, opacity_points,
                  unit_distance, step)
    coarse = render(volume, spacing, origin, camera, size, colour_table, colour_range,
                    opacity_points, unit_distance, 2.0 * step)
    d = np.abs(fine - coarse).max(axis=2)
    return fine, float(np.sqrt((d ** 2).mean()))
