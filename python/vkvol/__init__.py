"""vkvol: slice-based volume illumination on Vulkan, from Python.

    import numpy as np, vkvol
    density = np.random.rand(64, 64, 64).astype(np.float32)      # indexed [z, y, x]
    image = vkvol.render(density, spacing=(1, 1, 2), tf="auto")  # (512, 512, 4) float32
    vkvol.write_image("out.png", image)

Conventions, the same as the vkvol CLI and scene files (docs/FORMATS.md):

- Volumes are 3-D arrays indexed ``array[z, y, x]`` (numpy's and napari's order: x varies
  fastest in a C-ordered array). ``spacing`` and ``origin`` are in world (x, y, z) order, like every
  position and direction vkvol takes. Arrays from pyvista (``grid.point_data[...]`` reshaped in
  Fortran order) or nibabel (``img.dataobj`` is indexed [x, y, z]) are the transpose: pass
  ``array.T``, which is a view, not a copy.
- Arrays of int8, uint8, int16, uint16, int32, uint32, float16, float32 and float64 are read where
  they lie, with any strides: no copy is made on the host. Other dtypes (bool, 64-bit integers,
  non-native byte order) are converted once, to the nearest of those.
- Images are numpy arrays of shape (height, width, 4), float32, **linear and premultiplied**
  RGBA, row 0 at the top, composited over the scene's background as ``vkvol render`` does.
  ``write_image`` writes them as EXR (linear) or PNG (sRGB, straight alpha).
- Scene keys are the scene file's: every key of a scene JSON file can be passed as a keyword
  (``background=[0, 0, 0, 1]``, ``clip_planes=[[0, -1, 0, 0]]``, ``window_level=[400, 40]``), and
  a key given here replaces the scene's whole value for that key.
- Every error is a ``vkvol.Error`` subclass named after its kind (``InvalidArgumentError``, also a
  ValueError; ``IoError``, also an OSError; ``ParseError``; ``DeviceLimitError``; ...) carrying the
  engine's one-line message.
- The GIL is released while the engine loads, uploads and renders; one ``Renderer`` renders one
  frame at a time (calls from several threads take turns), separate Renderers render concurrently.
"""

from __future__ import annotations

import json
import os
import threading
import warnings
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _vkvol
from ._vkvol import (
    CancelledError,
    DeviceLimitError,
    Error,
    InternalError,
    InvalidArgumentError,
    IoError,
    NoDeviceError,
    ParseError,
    UnsupportedError,
    Volume,
    VulkanError,
)

__version__: str = _vkvol.__version__

__all__ = [
    "CancelledError", "DeviceLimitError", "Error", "InternalError", "InvalidArgumentError", "IoError",
    "NoDeviceError", "ParseError", "Renderer", "Scene", "TransferFunction", "UnsupportedError", "Volume",
    "VolumeWarning", "VulkanError", "devices", "load", "presets", "read_image", "reference", "render",
    "volume", "write_image",
]

Vec3 = Tuple[float, float, float]
VolumeLike = Union[Volume, np.ndarray, str, "os.PathLike[str]"]


class VolumeWarning(UserWarning):
    """Something about a volume's values vkvol handles by a documented rule (non-finite voxels)."""


# The element types a volume view takes as they are (vkvol/volume_view.h).
_VIEW_DTYPES = {np.dtype(t) for t in ("int8", "uint8", "int16", "uint16", "int32", "uint32",
                                     "float16", "float32", "float64")}


def _convertible(array: np.ndarray) -> np.ndarray:
    """The array itself when a view can read it, else one converted copy."""
    dtype = array.dtype
    if dtype.isnative and dtype in _VIEW_DTYPES:
        return array
    if dtype == np.bool_:
        return array.astype(np.uint8)
    if dtype.kind in "iuf" and dtype.newbyteorder("=") in _VIEW_DTYPES:
        return array.astype(dtype.newbyteorder("="))
    if dtype.kind in "iuf":  # 64-bit integers, long double: to the widest type a view takes
        return array.astype(np.float64)
    raise InvalidArgumentError(f"a volume cannot hold values of dtype {dtype} (use integers or floats)")


def _warn_non_finite(array: np.ndarray) -> None:
    """Warns once when floating-point voxels are NaN or infinite, counted slab by slab."""
    if array.dtype.kind != "f" or array.ndim != 3 or array.size == 0:
        return
    step = max(1, (1 << 22) // max(1, array[0].size))
    bad = 0
    for z in range(0, array.shape[0], step):
        bad += int(np.count_nonzero(~np.isfinite(array[z:z + step])))
    if bad:
        warnings.warn(f"vkvol: {bad} non-finite voxels (NaN, inf) render as the smallest or largest finite value",
                      VolumeWarning, stacklevel=3)


def volume(array: Any, spacing: Sequence[float] = (1.0, 1.0, 1.0), origin: Sequence[float] = (0.0, 0.0, 0.0),
           anatomy: Optional[str] = None, description: str = "") -> Volume:
    """A volume over ``array[z, y, x]``, without a copy (see the module's notes on dtypes).

    ``spacing`` and ``origin`` are world (x, y, z); ``anatomy`` is ``"ras"`` (NIfTI's patient
    frame), ``"lps"`` (DICOM's) or None: with one, the default camera faces the patient's front.
    Keep the array unchanged while the volume is in use: it is read where it lies.
    """
    a = _convertible(np.asarray(array))
    _warn_non_finite(a)
    return _vkvol.make_volume(a, _vec3(spacing, "spacing"), _vec3(origin, "origin"), anatomy, description)


def load(source: Union[str, "os.PathLike[str]"], component: int = -1) -> Volume:
    """Reads a volume file as ``vkvol render`` does (.vti .vtk .mha .mhd .nrrd .nhdr .nii .nii.gz,
    a DICOM directory) or a built-in one (``"demo:cloud?n=128"``). ``volume.array`` is the loaded
    memory, read-only. ``component`` picks one of a multi-component file's."""
    return _vkvol.load(os.fspath(source), component)


def _vec3(v: Sequence[float], name: str) -> Vec3:
    t = tuple(float(x) for x in np.asarray(v, dtype=np.float64).ravel())
    if len(t) != 3:
        raise InvalidArgumentError(f"{name} must have three values (x, y, z), not {len(t)}")
    return t  # type: ignore[return-value]


def _as_volume(source: Any, spacing: Optional[Sequence[float]], origin: Optional[Sequence[float]],
               anatomy: Optional[str]) -> Volume:
    if isinstance(source, (str, os.PathLike)):
        if spacing is not None or origin is not None or anatomy is not None:
            raise InvalidArgumentError("spacing, origin and anatomy come from the file; pass an array to set them")
        return load(source)
    if isinstance(source, Volume):
        if spacing is None and origin is None and anatomy is None:
            return source
        return volume(source.array, source.spacing if spacing is None else spacing,
                      source.origin if origin is None else origin,
                      source.anatomy if anatomy is None else anatomy, source.description)
    return volume(source, (1.0, 1.0, 1.0) if spacing is None else spacing,
                  (0.0, 0.0, 0.0) if origin is None else origin, anatomy)


class TransferFunction:
    """A transfer function in the TF JSON form of docs/FORMATS.md.

    ``TransferFunction([(0.0, (1, 1, 1), 0.0), (1.0, (1, 0.9, 0.8), 0.4)])`` places (value, sRGB
    colour, opacity) points over the normalised data range; points may also be dicts with the
    file's keys ("value", "color", "alpha", "transport", ...), and any other key of the file
    ("surface", "indirect", "reference_length", "value_space") goes in as a keyword.
    """

    def __init__(self, points: Sequence[Any], *, value_space: str = "normalized", **keys: Any) -> None:
        spec: dict = {"value_space": value_space, "points": [self._point(p) for p in points]}
        spec.update(keys)
        _vkvol.check_transfer_function(json.dumps(spec, default=_json_value), "TransferFunction")
        self._spec = spec

    @staticmethod
    def _point(p: Any) -> dict:
        if isinstance(p, Mapping):
            return dict(p)
        value, color, alpha = p
        return {"value": value, "color": list(color), "alpha": alpha}

    @classmethod
    def from_dict(cls, spec: Mapping[str, Any]) -> "TransferFunction":
        """The function a TF JSON object describes (checked now, with the engine's messages)."""
        tf = cls.__new__(cls)
        _vkvol.check_transfer_function(json.dumps(dict(spec), default=_json_value), "TransferFunction")
        tf._spec = dict(spec)
        return tf

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> "TransferFunction":
        """Reads vkvol's own TF JSON file."""
        with open(path, encoding="utf-8") as f:
            text = f.read()
        _vkvol.check_transfer_function(text, os.fspath(path))
        tf = cls.__new__(cls)
        tf._spec = json.loads(text)
        return tf

    def to_dict(self) -> dict:
        return json.loads(json.dumps(self._spec, default=_json_value))

    def __repr__(self) -> str:
        return f"TransferFunction({len(self._spec.get('points', []))} points, {self._spec.get('value_space')})"


class Scene:
    """A scene file's keys, with the directory its relative paths are resolved against."""

    def __init__(self, keys: Optional[Mapping[str, Any]] = None, base_dir: Optional[str] = None) -> None:
        self.keys: dict = dict(keys or {})
        self.base_dir: str = os.path.abspath(base_dir or os.getcwd())
        _vkvol.check_scene(json.dumps(self.keys, default=_json_value), "Scene", self.base_dir)
        self.warnings: list = []

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> "Scene":
        """Reads and checks a scene file as ``vkvol render`` does."""
        path = os.fspath(path)
        found = _vkvol.check_scene_file(path)
        with open(path, encoding="utf-8") as f:
            keys = json.load(f)
        scene = cls(keys, os.path.dirname(os.path.abspath(path)))
        scene.warnings = list(found)
        return scene

    def load_volume(self) -> Volume:
        """The scene's ``volume`` (a path relative to the scene's directory, or demo:NAME)."""
        return _vkvol.load_scene_volume(json.dumps(self.keys, default=_json_value), self.base_dir)

    def __repr__(self) -> str:
        return f"Scene({sorted(self.keys)}, base_dir={self.base_dir!r})"


def _json_value(x: Any) -> Any:
    if isinstance(x, TransferFunction):
        return x.to_dict()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, tuple):
        return list(x)
    raise InvalidArgumentError(f"a scene value cannot be {type(x).__name__}")


def _scene_json(scene: Optional[Scene], tf: Any, technique: Optional[str], camera: Any, lights: Any,
                size: Optional[Sequence[int]], slices: Optional[int], precision: Optional[str],
                keys: Mapping[str, Any]) -> Tuple[str, str]:
    """The scene file's JSON for these arguments, and its base directory."""
    d: dict = dict(scene.keys) if scene is not None else {}
    if tf is not None:
        d["transfer_function"] = tf.to_dict() if isinstance(tf, TransferFunction) else tf
    if technique is not None:
        d["technique"] = technique
    if camera is not None:
        d["camera"] = {"view": camera} if isinstance(camera, str) else camera
    if lights is not None:
        d["lights"] = [lights] if isinstance(lights, Mapping) else list(lights)
    if size is not None:
        if len(size) != 2:
            raise InvalidArgumentError("size is (height, width)")
        d["image"] = {"width": int(size[1]), "height": int(size[0])}
    if slices is not None:
        d["slices"] = slices
    if precision is not None:
        d["precision"] = precision
    d.update(keys)
    base_dir = scene.base_dir if scene is not None else os.getcwd()
    return json.dumps(d, default=_json_value), base_dir


class Renderer:
    """An engine on one Vulkan device, holding the volume it rendered last.

        r = vkvol.Renderer()
        v = r.upload(array, spacing=(0.5, 0.5, 1.0))
        for angle in range(0, 360, 10):
            img = r.render(v, camera={"direction": [...]})   # no re-upload

    ``device`` is a device index or a part of its name (``vkvol.devices()`` lists them); None picks
    $VKVOL_DEVICE, else a discrete GPU over an integrated one over a CPU driver. ``validate`` turns
    on the Khronos validation layers (``validation_message_count`` counts what they report).
    Rendering a different volume than the last uploads it first; Volume objects keep their arrays.
    """

    def __init__(self, device: Union[int, str, None] = None, *, validate: bool = False) -> None:
        self._engine = _vkvol.Engine("" if device is None else str(device), validate)

    @property
    def device(self) -> dict:
        """The device: name, type, driver, API version, memory."""
        return self._engine.device

    @property
    def validation_message_count(self) -> int:
        return self._engine.validation_message_count

    @property
    def last_stats(self) -> dict:
        """What the last render measured: technique, slices, light passes, GPU and host ms, device bytes."""
        return self._engine.last_stats

    def upload(self, source: VolumeLike, spacing: Optional[Sequence[float]] = None,
               origin: Optional[Sequence[float]] = None, anatomy: Optional[str] = None) -> Volume:
        """Makes ``source`` (an array, a Volume or a path) the engine's volume and returns it."""
        v = _as_volume(source, spacing, origin, anatomy)
        self._engine.upload(v)
        return v

    def render(self, volume: VolumeLike, *, scene: Optional[Scene] = None, tf: Any = None,
               technique: Optional[str] = None, camera: Any = None, lights: Any = None,
               size: Optional[Sequence[int]] = None, slices: Optional[int] = None,
               precision: Optional[str] = None, **scene_keys: Any) -> np.ndarray:
        """Renders ``volume``: an (h, w, 4) float32 array, linear premultiplied RGBA over the background.

        ``tf``: a preset name (``vkvol.presets()``), a transfer-function file (vkvol's JSON, a
        ParaView or 3D Slicer preset; relative to the scene's directory or the working one), a TF
        JSON dict or a TransferFunction; none chooses one from the histogram, as the CLI does. ``technique``: "half-angle" (the default:
        shadows), "view-aligned", "axis-aligned" or "translucent". ``camera``: a scene camera dict
        or a view name ("anterior", "+x", ...). ``lights``: scene light dicts (lit techniques
        without one get a key light that follows the camera). ``size``: (height, width), 512² by
        default. ``precision``: "8", "16f" or "32f". Any other scene file key as a keyword.
        """
        v = volume if isinstance(volume, Volume) else _as_volume(volume, None, None, None)
        text, base_dir = _scene_json(scene, tf, technique, camera, lights, size, slices, precision, scene_keys)
        return self._engine.render(v, text, base_dir)

    def plan(self, volume: VolumeLike, *, scene: Optional[Scene] = None, tf: Any = None,
             technique: Optional[str] = None, camera: Any = None, lights: Any = None,
             size: Optional[Sequence[int]] = None, slices: Optional[int] = None,
             precision: Optional[str] = None, **scene_keys: Any) -> dict:
        """The render plan ``render`` with the same arguments follows, as ``vkvol render --explain``
        prints it: technique, terms on and off with their reasons, passes, buffers and bytes."""
        v = volume if isinstance(volume, Volume) else _as_volume(volume, None, None, None)
        text, base_dir = _scene_json(scene, tf, technique, camera, lights, size, slices, precision, scene_keys)
        return self._engine.plan(v, text, base_dir)

    def close(self) -> None:
        """Releases the device now (otherwise when the Renderer is collected)."""
        self._engine.close()

    def __enter__(self) -> "Renderer":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


_default_lock = threading.Lock()
_default: Optional[Renderer] = None


def _default_renderer() -> Renderer:
    global _default
    with _default_lock:
        if _default is None:
            _default = Renderer()
        return _default


def render(volume: Optional[VolumeLike] = None, *, scene: Optional[Scene] = None,
           spacing: Optional[Sequence[float]] = None, origin: Optional[Sequence[float]] = None,
           anatomy: Optional[str] = None, tf: Any = None, technique: Optional[str] = None, camera: Any = None,
           lights: Any = None, size: Optional[Sequence[int]] = None, slices: Optional[int] = None,
           precision: Optional[str] = None, **scene_keys: Any) -> np.ndarray:
    """Renders a volume once: an (h, w, 4) float32 array, **linear premultiplied** RGBA, row 0 at
    the top, composited over the background exactly as ``vkvol render`` writes it.

    ``volume``: an array indexed [z, y, x] (with ``spacing``/``origin`` in x, y, z), a Volume, a
    file path or "demo:NAME"; None renders the scene's own volume. The other arguments are those
    of ``Renderer.render``. One-shot calls share one Renderer, created on first use.
    """
    if volume is None:
        if scene is None:
            raise InvalidArgumentError("give a volume, or a scene whose volume to render")
        v = scene.load_volume()
    else:
        v = _as_volume(volume, spacing, origin, anatomy)
    return _default_renderer().render(v, scene=scene, tf=tf, technique=technique, camera=camera, lights=lights,
                                      size=size, slices=slices, precision=precision, **scene_keys)


def reference(volume: VolumeLike, *, scene: Optional[Scene] = None, step: float = 0.0, threads: int = 0,
              spacing: Optional[Sequence[float]] = None, origin: Optional[Sequence[float]] = None,
              tf: Any = None, technique: Optional[str] = None, camera: Any = None, lights: Any = None,
              size: Optional[Sequence[int]] = None, **scene_keys: Any) -> np.ndarray:
    """The CPU reference of the same optical model in double precision (``vkvol render --reference``):
    emission-absorption for view- and axis-aligned, single scattering for half-angle. ``step`` is
    the ray step in world units (0: a quarter of the smallest spacing); ``threads`` 0 uses every core.
    An array volume is copied once to float for it. Slow by design: it is the truth, not a preview."""
    v = _as_volume(volume, spacing, origin, None)
    text, base_dir = _scene_json(scene, tf, technique, camera, lights, size, None, None, scene_keys)
    return _vkvol.reference(v, text, base_dir, float(step), int(threads))


def devices() -> list:
    """Every Vulkan device the loader sees: index, name, type, driver, memory."""
    return _vkvol.devices()


def presets() -> list:
    """The named transfer functions as (name, summary) pairs."""
    return _vkvol.presets()


def write_image(path: Union[str, "os.PathLike[str]"], image: np.ndarray, exr_float: bool = True) -> None:
    """Writes an (h, w, 4) linear premultiplied image as .exr (float, or half with
    ``exr_float=False``) or .png (sRGB, straight alpha), whole or not at all."""
    a = np.ascontiguousarray(image, dtype=np.float32)
    if a.ndim != 3 or a.shape[2] != 4:
        raise InvalidArgumentError(f"an image is an (h, w, 4) array, not {a.shape}")
    _vkvol.write_image(os.fspath(path), a, exr_float)


def read_image(path: Union[str, "os.PathLike[str]"]) -> np.ndarray:
    """Reads an EXR image vkvol wrote: (h, w, 4) float32, linear premultiplied."""
    return _vkvol.read_exr(os.fspath(path))
