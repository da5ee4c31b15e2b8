"""The rest of the package: plans, references, files, dtypes, stubs."""

import os

import numpy as np
import pytest

import vkvol

TRANSLUCENT_TF = vkvol.TransferFunction(
    [{"value": 0.0, "color": [1, 1, 1], "alpha": 0.0, "transport": [1, 1, 1]},
     {"value": 0.3, "color": [1, 0.9, 0.8], "alpha": 0.2, "transport": [0.9, 0.7, 0.5]},
     {"value": 1.0, "color": [1, 0.9, 0.8], "alpha": 0.5, "transport": [0.9, 0.7, 0.5]}],
    reference_length=0.05, indirect={"blur_angle_deg": 20})


def test_devices_and_presets_are_listed():
    devices = vkvol.devices()
    assert devices and {"index", "name", "type", "driver"} <= set(devices[0])
    names = [name for name, _ in vkvol.presets()]
    assert "ct-bone" in names and "auto" in names


def test_the_plan_says_what_runs_and_why(renderer, cloud):
    plan = renderer.plan(cloud, technique="translucent", tf=TRANSLUCENT_TF, size=(64, 64), slices=32)
    assert plan["requested"] == "translucent" and plan["technique"] == "translucent"
    assert plan["indirect_light"] and plan["light_passes"]
    terms = {t["name"]: t for t in plan["terms"]}
    assert terms["indirect light"]["on"] and terms["indirect light"]["reason"]
    light_buffers = [b for b in plan["buffers"] if "light buffer" in b["name"]]
    assert light_buffers and light_buffers[0]["count"] == 2  # ping-pong
    assert plan["device_bytes"] == sum(b["bytes"] for b in plan["buffers"])
    assert plan["preintegrated"] is False  # the function is smooth; "auto" leaves it off
    # The default transfer function has no indirect light, so translucency runs as half-angle.
    pruned = renderer.plan(cloud, technique="translucent", size=(64, 64), slices=32)
    assert pruned["technique"] == "half-angle" and not pruned["indirect_light"]
    assert pruned["transfer_function"].startswith("default")


def test_renders_converge_to_the_cpu_reference(renderer, cloud):
    keys = dict(technique="half-angle", size=(48, 48), tf="auto",
                lights=[{"type": "directional", "direction": [0.5, -0.6, -0.6], "intensity": 4}])
    truth = vkvol.reference(cloud, **keys)
    assert truth.shape == (48, 48, 4) and np.isfinite(truth).all()
    errors = []
    for slices in (32, 256):
        image = renderer.render(cloud, slices=slices, precision="32f", **keys)
        errors.append(np.sqrt(np.mean((image - truth) ** 2)) / np.sqrt(np.mean(truth ** 2)))
    assert errors[1] < errors[0] and errors[1] < 0.02, errors


def test_loaded_volumes_share_the_engines_memory_read_only():
    v = vkvol.load("demo:shell?n=32")
    assert v.shape == (32, 32, 32) and v.dims == (32, 32, 32) and v.dtype == "float32"
    assert not v.array.flags.writeable
    with pytest.raises(ValueError):
        v.array[0, 0, 0] = 1.0
    lo, hi = v.value_range()
    assert lo <= v.array.min() and hi >= v.array.max()
    assert "demo:shell" in v.description


@pytest.mark.parametrize("dtype", ["int8", "uint8", "int16", "uint16", "int32", "uint32", "float16", "float64"])
def test_every_view_type_is_read_without_a_copy_and_renders_as_float(renderer, dtype):
    rng = np.random.default_rng(3)
    values = rng.integers(0, 100, (24, 24, 24))
    a = values.astype(dtype)
    v = vkvol.volume(a)
    assert v.array is a and v.dtype == dtype
    # One transfer function over the data range for all ("auto" would bin integer data apart).
    tf = vkvol.TransferFunction([(0.0, (1, 1, 1), 0.0), (1.0, (1, 0.8, 0.6), 0.5)], reference_length=1.0)
    image = renderer.render(v, technique="view-aligned", size=(32, 32), slices=24, tf=tf)
    same = renderer.render(values.astype(np.float32), technique="view-aligned", size=(32, 32), slices=24, tf=tf)
    # 8- and 16-bit data go through unorm textures, equal to within their filtering precision
    # (lavapipe filters 8-bit texels in 8-bit fixed point); the others are float textures of the
    # same values.
    relative_rmse = np.sqrt(np.mean((image - same) ** 2) / np.mean(same ** 2))
    assert relative_rmse < {1: 2e-3, 2: 1e-4}.get(a.itemsize if dtype != "float16" else 4, 1e-7), relative_rmse


@pytest.mark.parametrize("make", [lambda a: a > 50, lambda a: a.astype(np.int64), lambda a: a.astype(">f4")])
def test_other_dtypes_are_converted_once(renderer, make):
    a = np.random.default_rng(4).integers(0, 100, (16, 16, 16))
    v = vkvol.volume(make(a))
    assert v.dtype in ("uint8", "float64", "float32")
    assert np.isfinite(renderer.render(v, size=(16, 16), slices=8)).all()


def test_images_round_trip_through_exr_and_png(tmp_path, renderer, cloud):
    image = renderer.render(cloud, size=(40, 56), slices=16)
    vkvol.write_image(tmp_path / "a.exr", image)
    assert np.array_equal(vkvol.read_image(tmp_path / "a.exr"), image)
    vkvol.write_image(tmp_path / "a.png", image)
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_scene_file_brings_its_volume_and_keys(tmp_path):
    (tmp_path / "s.json").write_text('{"volume": "demo:wax?n=24", "technique": "view-aligned", '
                                     '"image": {"width": 24, "height": 20}}')
    scene = vkvol.Scene.from_file(tmp_path / "s.json")
    assert scene.keys["technique"] == "view-aligned" and scene.base_dir == str(tmp_path)
    assert scene.load_volume().shape == (24, 24, 24)
    assert vkvol.render(scene=scene).shape == (20, 24, 4)
    assert vkvol.render(scene=scene, size=(8, 8)).shape == (8, 8, 4)  # a keyword replaces the scene's key


def test_camera_views_and_anatomy(renderer):
    a = np.zeros((20, 30, 40), np.float32)
    a[5:15, 10:20, 5:35] = 1.0
    v = vkvol.volume(a, spacing=(1, 1, 2), anatomy="ras")
    assert v.anatomy == "ras" and v.dims == (40, 30, 20)
    assert v.bounds == ((0.0, 0.0, 0.0), (39.0, 29.0, 38.0))
    front = renderer.render(v, camera="anterior", size=(32, 32), slices=16, tf="auto")
    top = renderer.render(v, camera="superior", size=(32, 32), slices=16, tf="auto")
    assert not np.array_equal(front, top)
    with pytest.raises(vkvol.InvalidArgumentError, match="anatomy"):
        vkvol.volume(a, anatomy="sideways")


def test_type_stubs_are_installed():
    stub = os.path.join(os.path.dirname(vkvol.__file__), "_vkvol.pyi")
    text = open(stub).read()
    assert "class Engine" in text and "def render(" in text and "class Volume" in text
    assert os.path.exists(os.path.join(os.path.dirname(vkvol.__file__), "py.typed"))
