"""A Python render is the CLI's render: the same scene keys give the same float pixels, bit for bit,
whether the volume comes from the scene file, from vkvol.load or from a numpy array."""

import json
import os
import subprocess

import numpy as np
import pytest

import vkvol

SMALL = {"image": {"width": 160, "height": 128}, "slices": 96}

CLOUD_TF = {
    "reference_length": 0.05,
    "value_space": "normalized",
    "points": [
        {"value": 0.0, "color": [1, 1, 1], "alpha": 0.0, "transport": [1, 1, 1]},
        {"value": 0.2, "color": [0.95, 0.97, 1.0], "alpha": 0.0, "transport": [1, 1, 1]},
        {"value": 0.5, "color": [1.0, 0.9, 0.8], "alpha": 0.25, "transport": [0.95, 0.8, 0.6]},
        {"value": 1.0, "color": [1.0, 0.85, 0.7], "alpha": 0.6, "transport": [0.9, 0.7, 0.5]},
    ],
    "surface": {"weight": 0.4},
    "indirect": {"blur_angle_deg": 25, "blur_reference_distance": 0.1},
}

SCENES = {
    "view-aligned": {"technique": "view-aligned", "precision": "16f"},
    "half-angle": {
        "technique": "half-angle",
        "lights": [{"type": "directional", "direction": [0.6, -0.7, -0.4], "intensity": 20.0}],
    },
    "translucent": {"technique": "translucent", "precision": "32f"},
}


def cli_render(cli, tmp_path, keys):
    scene = dict(volume="demo:cloud?n=64", transfer_function=CLOUD_TF,
                 camera={"direction": [-0.35, -0.15, -1.0], "fov_deg": 26}, exr_pixel_type="float", **SMALL, **keys)
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    out = tmp_path / "cli.exr"
    run = subprocess.run([cli, "render", str(path), "-o", str(out), "--quiet"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return path, vkvol.read_image(out)


@pytest.mark.parametrize("technique", sorted(SCENES))
def test_render_equals_the_cli_bit_for_bit(cli, tmp_path, cloud, technique):
    scene_path, expected = cli_render(cli, tmp_path, SCENES[technique])

    from_scene = vkvol.render(scene=vkvol.Scene.from_file(scene_path))
    assert from_scene.dtype == np.float32 and from_scene.shape == (128, 160, 4)
    assert np.array_equal(from_scene, expected)

    # The same keys as arguments, on the demo volume as an array of the application's.
    demo = vkvol.load("demo:cloud?n=64")
    keys = dict(SCENES[technique])
    from_array = vkvol.render(cloud, spacing=demo.spacing, origin=demo.origin, tf=vkvol.TransferFunction.from_dict(CLOUD_TF),
                              camera={"direction": [-0.35, -0.15, -1.0], "fov_deg": 26},
                              size=(128, 160), slices=96, **keys)
    assert np.array_equal(from_array, expected)


def test_the_demo_scene_file_renders_as_the_cli_writes_it(cli, tmp_path):
    # The repository's own demo scene, its volume resolved against the scene's directory.
    path = os.path.join(os.environ["VKVOL_REPO"], "scenes", "demo.json")
    scene = vkvol.Scene.from_file(path)
    out = tmp_path / "demo.exr"
    run = subprocess.run([cli, "render", path, "-o", str(out), "--quiet", "--size", "128x128", "--slices", "64",
                          "--exr-float"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    image = vkvol.render(scene=scene, size=(128, 128), slices=64)
    assert np.array_equal(image, vkvol.read_image(out))
