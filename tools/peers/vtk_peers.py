#!/usr/bin/env python3
"""Times VTK's volume mappers against vkvol on the same scenes, in one run on one machine.

Why it exists: `vkvol bench` says how fast vkvol is against itself; a peer run on the same CPU, at
the same image size, camera, transfer function and sample distance says whether that speed is any
good. VTK is the peer most users would otherwise reach for: its GPU ray caster (unshaded, and with
its volumetric shadows) and its CPU ray caster, here on Mesa llvmpipe, offscreen.

Each scene is rewritten into OUT/scenes/ with everything the two renderers must agree on pinned:
an explicit camera (fitted as docs/FORMATS.md describes), one world-space light, the image size,
32f buffers and pre-integration off (VTK classifies per sample). vkvol's slice spacing for the
scene's slice count becomes VTK's sample distance, and vkvol's alpha per reference length L becomes
VTK's scalar opacity with unit distance L (both mean extinction -ln(1 - a)/L). vkvol is timed by
`vkvol bench` on the rewritten scenes (GPU timestamps); VTK by the wall clock around Render() and
a glFinish. Each renderer's picture is saved as PNG beside the table so the framing can be checked.
Run it through tools/peers/run.sh, which makes its virtual environment.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

try:
    import numpy as np
    import vkvol
except ImportError as e:
    sys.exit(f"peers: {e.msg}; run the script through tools/peers/run.sh, which installs what it needs")

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_SCENES = ["scenes/demo.json", "scenes/wax.json", "tools/peers/bone_shell.json"]  # from the repository root
GL_WINDOWS = {"egl": "vtkEGLRenderWindow", "osmesa": "vtkOSOpenGLRenderWindow", "x": "vtkXOpenGLRenderWindow"}
UNSUPPORTED_KEYS = ("crop", "crop_voxels", "clip_planes", "window_level", "sample_distance")


class PeerError(Exception):
    pass


def unit(v):
    v = np.asarray(v, float)
    n = np.linalg.norm(v)
    if not n > 0:
        raise PeerError(f"zero vector {list(v)}")
    return v / n


def transfer_points(scene, volume):
    """The scene's transfer function as (data values, rgb, alpha) and its reference length."""
    tf = scene.keys.get("transfer_function")
    if isinstance(tf, str):
        path = Path(scene.base_dir) / tf
        if not path.is_file():
            raise PeerError(f"transfer_function '{tf}': only inline or vkvol JSON files are supported (no presets)")
        tf = vkvol.TransferFunction.from_file(str(path)).to_dict()
    if not isinstance(tf, dict) or not tf.get("points"):
        raise PeerError("the scene needs a transfer function with points")
    lo, hi = volume.value_range()
    normalized = tf.get("value_space", "data") == "normalized"
    values = np.array([p["value"] for p in tf["points"]], float)
    values = lo + values * (hi - lo) if normalized else values
    rgb = np.array([p.get("color", [1, 1, 1]) for p in tf["points"]], float)
    alpha = np.array([p.get("alpha", 0.0) for p in tf["points"]], float)
    return tf, values, rgb, alpha, float(tf.get("reference_length", 1.0))


def visible_box(volume, values, alpha):
    """World box of the voxels the transfer function makes visible, grown by one voxel."""
    seen = np.interp(np.asarray(volume.array, np.float32), values, alpha) > 0
    if not seen.any():
        return np.array(volume.bounds[0]), np.array(volume.bounds[1])
    zyx = [np.nonzero(seen.any(axis=tuple(a for a in range(3) if a != k)))[0] for k in range(3)]
    lo = np.array([max(zyx[k][0] - 1, 0) for k in (2, 1, 0)])
    hi = np.array([min(zyx[k][-1] + 1, seen.shape[k] - 1) for k in (2, 1, 0)])
    return np.add(volume.origin, lo * np.array(volume.spacing)), np.add(volume.origin, hi * np.array(volume.spacing))


def explicit_camera(cam, box, aspect):
    """The scene camera as an explicit look-at, fitted like vkvol's direction mode."""
    if "view" in cam:
        raise PeerError("camera.view is not supported; give camera.direction or camera.position")
    lo, hi = box
    centre, radius = (lo + hi) / 2, 0.5 * float(np.linalg.norm(hi - lo))
    fov = float(cam.get("fov_deg", 30.0))
    out = {"projection": cam.get("projection", "perspective"), "fov_deg": fov}
    direction = unit(cam.get("direction", [-0.4, -0.5, -1.0]))
    target = np.asarray(cam.get("target", centre), float)
    if "position" in cam:
        position = np.asarray(cam["position"], float)
        direction = unit(target - position)
    elif out["projection"] == "perspective":
        tan_v = math.tan(math.radians(fov / 2))
        half = min(math.atan(tan_v), math.atan(tan_v * aspect))
        position = target - direction * 1.02 * radius / math.sin(half)
    else:
        position = target - direction * 2 * radius
    if out["projection"] == "orthographic":
        out["ortho_height"] = float(cam.get("ortho_height", 1.02 * 2 * radius * max(1.0, 1.0 / aspect)))
    up = cam.get("up")
    if up is None:
        up = [0, 0, 1 if direction[1] > 0 else -1] if abs(direction[1]) > math.cos(math.radians(1)) else [0, 1, 0]
    out.update(position=position.tolist(), target=target.tolist(), up=list(map(float, up)))
    return out


def world_light(scene_lights, cam):
    """One directional light in world space (vkvol's camera key light when the scene has none)."""
    forward = unit(np.subtract(cam["target"], cam["position"]))
    right = unit(np.cross(forward, cam["up"]))
    frame = np.stack([right, np.cross(right, forward), -forward], axis=1)  # camera x, y, z in world
    if not scene_lights:
        return {"type": "directional", "direction": (frame @ unit([0.5, -0.6, -1.0])).tolist(),
                "color": [1.0, 1.0, 1.0], "intensity": 4 * math.pi}
    if len(scene_lights) != 1 or scene_lights[0].get("type", "directional") != "directional":
        raise PeerError("VTK's shadows are compared for one directional light only")
    light = dict({"direction": [0.0, -1.0, 0.0]}, **scene_lights[0])
    if light.pop("space", "world") == "camera":
        light["direction"] = (frame @ unit(light["direction"])).tolist()
    return light


def prepare(path, out, size, slices):
    """Loads a scene and writes its pinned copy to OUT/scenes/; returns what VTK needs of it."""
    scene = vkvol.Scene.from_file(str(path))
    for key in UNSUPPORTED_KEYS:
        if key in scene.keys:
            raise PeerError(f"{path}: '{key}' is not supported by the peer comparison")
    volume = scene.load_volume()
    tf, values, rgb, alpha, ref_length = transfer_points(scene, volume)
    cam = explicit_camera(scene.keys.get("camera", {}), visible_box(volume, values, alpha), size[0] / size[1])
    light = world_light(scene.keys.get("lights", []), cam)
    pinned = {k: v for k, v in scene.keys.items() if k not in ("output", "technique", "precision", "volume")}
    source = scene.keys.get("volume", "demo:cloud")
    resolve = lambda s: s if s.startswith("demo:") else str(Path(scene.base_dir) / s)  # noqa: E731
    source = resolve(source) if isinstance(source, str) else dict(source, source=resolve(source["source"]))
    pinned.update(volume=source,
                  transfer_function=tf, camera=cam, lights=[light], technique="view-aligned",
                  slices=slices or int(scene.keys.get("slices", 256)), precision="32f", preintegration="off",
                  image={"width": size[0], "height": size[1]})
    pinned_path = out / "scenes" / Path(path).name
    pinned_path.parent.mkdir(parents=True, exist_ok=True)
    pinned_path.write_text(json.dumps(pinned, indent=2) + "\n")
    return {"name": Path(path).stem, "path": pinned_path, "scene": pinned, "volume": volume,
            "tf": (values, rgb, alpha, ref_length), "background": pinned.get("background", [0, 0, 0, 1])}


def render_vkvol_images(case, out):
    """vkvol's two pictures, and its slice spacing (the sample distance VTK is given)."""
    renderer = vkvol.Renderer()
    scene = vkvol.Scene.from_file(str(case["path"]))
    images = {}
    for technique in ("view-aligned", "half-angle"):
        images[technique] = renderer.render(case["volume"], scene=scene, technique=technique)
        vkvol.write_image(str(out / f"{case['name']}-vkvol-{technique}.png"), images[technique])
        if technique == "view-aligned":
            case["sample_distance"] = float(renderer.last_stats["sample_distance"])
    case["device"] = renderer.device["name"]
    renderer.close()
    return images


def probe_gl_window(choice):
    """The first OpenGL window class that renders offscreen here, tried in a child process."""
    probe = ("from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkRenderer\n"
             "import vtkmodules.vtkRenderingOpenGL2\n"
             "w = vtkRenderWindow(); w.SetOffScreenRendering(1); w.SetSize(8, 8); w.AddRenderer(vtkRenderer())\n"
             "w.Render(); caps = w.ReportCapabilities()\n"
             "print(w.GetClassName(), [l.split(':', 1)[1].strip() for l in caps.splitlines() "
             "if l.startswith('OpenGL renderer string')][0], sep='|')\n")
    tried = []
    for key in ([choice] if choice != "auto" else ["egl", "osmesa", "x"]):
        env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW=GL_WINDOWS[key])
        r = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=120)
        lines = [l for l in r.stdout.splitlines() if "|" in l]
        if r.returncode == 0 and lines and lines[-1].split("|")[0] == GL_WINDOWS[key]:
            return GL_WINDOWS[key], lines[-1].split("|")[1]
        tried.append(f"{GL_WINDOWS[key]}: {(r.stderr.strip().splitlines() or ['no window'])[-1]}")
    raise PeerError("no offscreen OpenGL window works (" + "; ".join(tried) + "); with xvfb-run installed, "
                    "run under `xvfb-run -a` with --gl-window x")


def vtk_image_data(volume):
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    image = vtkImageData()
    image.SetDimensions(*volume.dims)
    image.SetSpacing(*volume.spacing)
    image.SetOrigin(*volume.origin)
    # array[z, y, x] flattened in C order runs x fastest, as VTK's point order does.
    image.GetPointData().SetScalars(numpy_to_vtk(np.ascontiguousarray(volume.array).ravel(), deep=True))
    return image


def vtk_render(case, kind, args):
    """Times one VTK mapper on the case; returns per-frame ms and the (h, w, 4) linear image."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkFloatArray
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkLight, vtkRenderWindow, vtkRenderer,
                                             vtkVolume, vtkVolumeProperty)
    from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
    from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper
    values, rgb, alpha, ref_length = case["tf"]
    colour, opacity = vtkColorTransferFunction(), vtkPiecewiseFunction()
    for v, c, a in zip(values, rgb, alpha):
        colour.AddRGBPoint(v, *c)
        opacity.AddPoint(v, a)
    prop = vtkVolumeProperty()
    prop.SetColor(colour)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(ref_length)  # same extinction as vkvol's alpha per reference length
    prop.SetInterpolationTypeToLinear()
    prop.SetShade(kind == "gpu-shadows")
    prop.SetAmbient(0.0)  # vkvol's single scattering has no ambient or specular term
    prop.SetDiffuse(1.0)
    prop.SetSpecular(0.0)
    prop.SetScatteringAnisotropy(0.0)

    mapper = vtkFixedPointVolumeRayCastMapper() if kind == "cpu" else vtkOpenGLGPUVolumeRayCastMapper()
    mapper.SetInputData(vtk_image_data(case["volume"]))
    mapper.AutoAdjustSampleDistancesOff()
    mapper.LockSampleDistanceToInputSpacingOff()
    mapper.SetSampleDistance(case["sample_distance"])
    mapper.SetImageSampleDistance(1.0)
    if kind == "gpu-shadows":
        # 2: the volumetric model alone; at 1 its gradient shading still dominates on sharp surfaces.
        mapper.SetVolumetricScatteringBlending(2.0)
        mapper.SetGlobalIlluminationReach(args.gi_reach)
    actor = vtkVolume()
    actor.SetMapper(mapper)
    actor.SetProperty(prop)

    ren = vtkRenderer()
    ren.SetBackground(*case["background"][:3])
    ren.AddVolume(actor)
    ren.AutomaticLightCreationOff()
    light_spec = case["scene"]["lights"][0]
    light = vtkLight()
    light.SetLightTypeToSceneLight()
    light.PositionalOff()
    light.SetPosition(*(-unit(light_spec["direction"])))  # VTK's light travels from position to focus
    light.SetFocalPoint(0.0, 0.0, 0.0)
    light.SetColor(*light_spec.get("color", [1, 1, 1]))
    # VTK's phase function lacks vkvol's 1/(4 pi) (isotropic: VTK 1, vkvol 1/(4 pi)).
    light.SetIntensity(float(light_spec.get("intensity", 1.0)) / (4 * math.pi))
    ren.AddLight(light)
    cam_spec, cam = case["scene"]["camera"], ren.GetActiveCamera()
    cam.SetPosition(*cam_spec["position"])
    cam.SetFocalPoint(*cam_spec["target"])
    cam.SetViewUp(*cam_spec["up"])
    cam.SetViewAngle(cam_spec["fov_deg"])  # vertical, as vkvol's fov_deg
    if cam_spec["projection"] == "orthographic":
        cam.ParallelProjectionOn()
        cam.SetParallelScale(cam_spec["ortho_height"] / 2)
    ren.ResetCameraClippingRange()

    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*args.size)
    window.AddRenderer(ren)

    def frame():
        t0 = time.perf_counter()
        window.Render()
        window.WaitForCompletion()  # glFinish
        return 1000.0 * (time.perf_counter() - t0)

    first = [frame() for _ in range(args.warmup)]
    times, start = [], time.perf_counter()
    while len(times) < args.frames and (not times or time.perf_counter() - start < args.budget):
        times.append(frame())
    pixels = vtkFloatArray()
    window.GetRGBAPixelData(0, 0, args.size[0] - 1, args.size[1] - 1, 0, pixels)
    image = vtk_to_numpy(pixels).reshape(args.size[1], args.size[0], 4)[::-1].copy()  # VTK's row 0 is the bottom
    image[..., 3] = 1.0
    window.Finalize()
    return times, first, image


def run_bench(cases, args, out):
    """`vkvol bench` over the pinned scenes; {(scene, technique): row of bench.json}."""
    cmd = [str(args.vkvol), "bench", *[str(c["path"]) for c in cases], "--sweep", "technique=view-aligned,half-angle",
           "--sweep", f"slices={args.slices_list}", "--sweep", "precision=32f", "--sweep", "light-buffer=1",
           "--frames", str(args.frames), "--warmup", str(args.warmup), "--no-ceiling", "--out", str(out / "vkvol-bench"),
           "--cache", str(out / "vkvol-bench" / "cache")]
    log = out / "vkvol-bench.log"
    with open(log, "w") as f:
        try:
            rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT).returncode
        except OSError as e:
            raise PeerError(f"cannot run {args.vkvol}: {e.strerror}") from None
    if rc != 0:
        raise PeerError(f"vkvol bench failed (exit {rc}); see {log}")
    rows = json.loads((out / "vkvol-bench" / "bench.json").read_text())["points"]
    return {(r["scene"], r["technique"], r["slices"]): r for r in rows}


def rel_diff(image, reference):
    """Relative RMS difference of the linear RGB of two pictures, both clipped to [0, 1] as VTK's
    8-bit framebuffer clips its own."""
    a, b = (np.clip(i[..., :3].astype(float), 0.0, 1.0) for i in (image, reference))
    return float(np.sqrt(np.mean((a - b) ** 2) / max(np.mean(b ** 2), 1e-12)))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog="Run through tools/peers/run.sh.")
    p.add_argument("scenes", nargs="*", type=Path, help="scene files [default: " + " ".join(DEFAULT_SCENES) + "]")
    p.add_argument("--out", type=Path, default=ROOT / "out" / "peers", help="output folder [default: out/peers]")
    p.add_argument("--size", default="512x512", help="image size WxH [default: %(default)s]")
    p.add_argument("--slices", type=int, default=0, help="vkvol slices, whose spacing is VTK's sample distance "
                   "[default: each scene's]")
    p.add_argument("--frames", type=int, default=5, help="timed frames per renderer [default: %(default)s]")
    p.add_argument("--warmup", type=int, default=1, help="untimed frames first [default: %(default)s]")
    p.add_argument("--budget", type=float, default=60.0, help="seconds after which a VTK renderer stops taking "
                   "timed frames (at least one is taken) [default: %(default)s]")
    p.add_argument("--renderers", default="gpu,gpu-shadows,cpu", help="VTK mappers: gpu (ray caster, unshaded), "
                   "gpu-shadows (its volumetric shadows), cpu (fixed-point ray caster) [default: %(default)s]")
    p.add_argument("--gi-reach", type=float, default=1.0, help="VTK GlobalIlluminationReach: fraction of the volume "
                   "a shadow ray crosses; 1 casts shadows from anywhere, as vkvol's do [default: %(default)s]")
    p.add_argument("--gl-window", choices=["auto", *GL_WINDOWS], default="auto",
                   help="VTK's offscreen OpenGL: EGL, OSMesa or X; auto takes the first that works [default: auto]")
    p.add_argument("--vkvol", type=Path, default=ROOT / "build" / "apps" / "vkvol", help="vkvol CLI "
                   "[default: build/apps/vkvol]")
    args = p.parse_args()
    try:
        size = tuple(int(v) for v in args.size.lower().split("x"))
        assert len(size) == 2 and min(size) > 0
    except (ValueError, AssertionError):
        p.error(f"--size must be WxH, e.g. 512x512 (got '{args.size}')")
    args.size = size
    args.scenes = args.scenes or [ROOT / s for s in DEFAULT_SCENES]
    args.renderers = args.renderers.split(",")
    if not set(args.renderers) <= {"gpu", "gpu-shadows", "cpu"}:
        p.error(f"--renderers: unknown mapper in '{','.join(args.renderers)}' (gpu, gpu-shadows, cpu)")
    if args.frames < 1 or args.warmup < 0:
        p.error("--frames must be >= 1 and --warmup >= 0")
    if not args.vkvol.is_file():
        p.error(f"--vkvol: no vkvol CLI at {args.vkvol} (build it with tools/build.sh)")
    for s in args.scenes:
        if not s.is_file():
            p.error(f"no scene file '{s}'")
    if len({s.stem for s in args.scenes}) < len(args.scenes):
        p.error("scene files must have different names (vkvol bench names its rows by them)")
    return args


def main():
    args = parse_args()
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    window_class, gl_renderer = probe_gl_window(args.gl_window)
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = window_class
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL classes)
    from vtkmodules.vtkCommonCore import vtkVersion
    print(f"peers: VTK {vtkVersion.GetVTKVersionFull()}, {window_class} on {gl_renderer}", file=sys.stderr)

    load_before = os.getloadavg()[0]  # the machine may be shared: say how busy it was
    cases = [prepare(s, out, args.size, args.slices) for s in args.scenes]
    vk_images = {}
    for c in cases:
        vk_images[c["name"]] = render_vkvol_images(c, out)
    slice_counts = sorted({c["scene"]["slices"] for c in cases})
    args.slices_list = ",".join(map(str, slice_counts))
    print(f"peers: vkvol bench on {len(cases)} scenes", file=sys.stderr)
    bench = run_bench(cases, args, out)

    rows = []
    for c in cases:
        n, slices = c["name"], c["scene"]["slices"]
        vk = {t: bench[(n, t, slices)] for t in ("view-aligned", "half-angle")}
        base = {"scene": n, "volume": c["scene"]["volume"], "slices": slices, "sample_distance": c["sample_distance"]}
        for t, r in vk.items():
            light = ", light buffer 1:1" if t == "half-angle" else ""
            rows.append(dict(base, renderer=f"vkvol {t}", ms=r["gpu_ms_median"], host_ms=r["host_ms_median"],
                             frames=r["frames"], reference_error=r["rel_rmse"], image=f"{n}-vkvol-{t}.png",
                             settings=f"{slices} slices, 32f{light}; {100 * r['rel_rmse']:.1f}% from reference"))
        for kind in args.renderers:
            print(f"peers: {n}: VTK {kind}", file=sys.stderr)
            times, first, image = vtk_render(c, kind, args)
            model = "half-angle" if kind == "gpu-shadows" else "view-aligned"
            vkvol.write_image(str(out / f"{n}-vtk-{kind}.png"), image)
            settings = {"gpu": "GPU ray caster, unshaded", "cpu": "fixed-point CPU ray caster, unshaded",
                        "gpu-shadows": f"GPU ray caster, volumetric shadows, reach {args.gi_reach:g}"}[kind]
            rows.append(dict(base, renderer=f"VTK {kind}", ms=statistics.median(times), host_ms=None, frames=len(times),
                             warmup_ms=first, settings=settings + f", step {c['sample_distance']:.4g}",
                             image=f"{n}-vtk-{kind}.png", diff_vs_vkvol=rel_diff(image, vk_images[n][model])))
        for r in rows:
            if r["scene"] == n:
                r["vs_vkvol_view_aligned"] = r["ms"] / vk["view-aligned"]["gpu_ms_median"]
                r["vs_vkvol_half_angle"] = r["ms"] / vk["half-angle"]["gpu_ms_median"]

    header = (f"VTK {vtkVersion.GetVTKVersionFull()} ({window_class}, {gl_renderer}); vkvol on {cases[0]['device']}; "
              f"{args.size[0]}x{args.size[1]}; medians of up to {args.frames} frames after {args.warmup} warm-up; "
              f"load average {load_before:.1f} before, {os.getloadavg()[0]:.1f} after.")
    write_report(rows, header, out)
    (out / "peers.json").write_text(json.dumps({
        "vtk": vtkVersion.GetVTKVersionFull(), "gl_window": window_class, "gl_renderer": gl_renderer,
        "vkvol_device": cases[0]["device"], "size": args.size, "frames": args.frames, "warmup": args.warmup,
        "load_average": [load_before, os.getloadavg()[0]], "command": " ".join(["tools/peers/run.sh", *sys.argv[1:]]), "rows": rows},
        indent=2) + "\n")
    print(f"peers: wrote peers.md, peers.json and the pictures to {out}", file=sys.stderr)


def write_report(rows, header, out):
    lines = [header + " vkvol: GPU timestamps (host ms in brackets), and its error against its own CPU reference "
             "(vkvol bench, 128x128); VTK: wall clock around Render() + glFinish. Ratios: this renderer's ms over "
             "vkvol's. Diff: relative RMS difference of the picture from vkvol's of the same model (view-aligned "
             "for unshaded, half-angle for shadows), clipped to [0, 1].", "",
             "| scene | renderer | settings | frames | ms | ÷ vkvol view-aligned | ÷ vkvol half-angle | diff |",
             "|---|---|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        ms = f"{r['ms']:.0f}" + (f" ({r['host_ms']:.0f})" if r["host_ms"] else "")
        diff = f"{100 * r['diff_vs_vkvol']:.1f}%" if r["renderer"].startswith("VTK") else "–"
        lines.append(f"| {r['scene']} | {r['renderer']} | {r['settings']} | {r['frames']} | {ms} | "
                     f"{r['vs_vkvol_view_aligned']:.2f} | {r['vs_vkvol_half_angle']:.2f} | {diff} |")
    table = "\n".join(lines) + "\n"
    print(table)
    (out / "peers.md").write_text(table)


if __name__ == "__main__":
    try:
        main()
    except PeerError as e:
        sys.exit(f"peers: {e}")
    except vkvol.Error as e:
        sys.exit(f"peers: vkvol: {e}")
