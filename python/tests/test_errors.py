"""Bad input raises the vkvol.Error subclass of its kind with the engine's message; nothing crashes."""

import json
import warnings

import numpy as np
import pytest

import vkvol


def test_the_error_classes_form_one_hierarchy():
    for cls in (vkvol.InvalidArgumentError, vkvol.IoError, vkvol.ParseError, vkvol.UnsupportedError,
                vkvol.DeviceLimitError, vkvol.VulkanError, vkvol.NoDeviceError, vkvol.InternalError,
                vkvol.CancelledError):
        assert issubclass(cls, vkvol.Error) and cls.__module__ == "vkvol"
    assert issubclass(vkvol.InvalidArgumentError, ValueError)
    assert issubclass(vkvol.IoError, OSError)


@pytest.mark.parametrize("array, error, words", [
    (np.zeros((4, 4, 4, 2), np.float32), vkvol.InvalidArgumentError, "3-D array"),
    (np.zeros((4, 4), np.float32), vkvol.InvalidArgumentError, "3-D array"),
    (np.zeros((0, 4, 4), np.float32), vkvol.InvalidArgumentError, "empty"),
    (np.zeros((4, 4, 4), np.complex64), vkvol.InvalidArgumentError, "dtype complex64"),
    ([[[1.0]]], None, None),  # nested lists are an array too
    ("no-such-volume.nii", vkvol.IoError, "no-such-volume.nii"),
])
def test_bad_arrays_raise_their_kind(renderer, array, error, words):
    if error is None:
        assert np.isfinite(renderer.render(array, size=(16, 16), slices=4)).all()
        return
    with pytest.raises(error, match=words):
        renderer.render(array, size=(16, 16))


def test_an_array_that_is_not_3d_names_its_shape():
    with pytest.raises(vkvol.InvalidArgumentError, match=r"3-D array indexed \[z, y, x\]; got shape \(4, 4, 4, 2\)") as e:
        vkvol.volume(np.zeros((4, 4, 4, 2)))
    assert e.value.code == "invalid argument"


def test_bad_spacing_names_the_field():
    with pytest.raises(vkvol.InvalidArgumentError, match="spacing"):
        vkvol.volume(np.zeros((4, 4, 4)), spacing=(1, 0, 1))
    with pytest.raises(vkvol.InvalidArgumentError, match="three values"):
        vkvol.volume(np.zeros((4, 4, 4)), spacing=(1, 1))


def test_non_finite_voxels_warn_and_render_finite(renderer):
    a = np.random.default_rng(1).random((16, 16, 16)).astype(np.float32)
    a[3, 4, 5] = np.nan
    a[7, 7, 7] = np.inf
    with pytest.warns(vkvol.VolumeWarning, match="2 non-finite voxels"):
        v = vkvol.volume(a)
    image = renderer.render(v, size=(32, 32), slices=16)
    assert np.isfinite(image).all()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vkvol.volume(np.nan_to_num(a, posinf=1.0))


def test_unknown_scene_keys_and_bad_values_name_the_key(renderer, cloud):
    with pytest.raises(vkvol.ParseError, match="vkvol.render: unknown key 'fvo'"):
        renderer.render(cloud, fvo=30)
    with pytest.raises(vkvol.InvalidArgumentError, match="technique"):
        renderer.render(cloud, technique="ray-casting")
    with pytest.raises(vkvol.InvalidArgumentError, match="precision"):
        renderer.render(cloud, precision="64f")
    # A name that is no preset is a transfer-function file, as for `vkvol render --tf`.
    with pytest.raises(vkvol.IoError, match="cannot open transfer function .*bone"):
        renderer.render(cloud, tf="bone")
    with pytest.raises(vkvol.InvalidArgumentError, match="size is"):
        renderer.render(cloud, size=(16,))


def test_bad_transfer_functions_are_refused_when_made():
    with pytest.raises(vkvol.InvalidArgumentError):
        vkvol.TransferFunction([(0.5, (1, 1, 1), 0.2), (0.1, (1, 1, 1), 0.2)])  # unsorted
    with pytest.raises(vkvol.Error):
        vkvol.TransferFunction([(0.0, (1, 1, 1), 2.0)])  # opacity beyond 1


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(vkvol.IoError, match="missing.nrrd"):
        vkvol.load(tmp_path / "missing.nrrd")
    bad = tmp_path / "bad.json"
    bad.write_text('{"technique": "half-angle",')
    with pytest.raises(vkvol.ParseError, match="bad.json"):
        vkvol.Scene.from_file(bad)
    garbage = tmp_path / "garbage.nrrd"
    garbage.write_bytes(b"NRRD0004\ntype: float\ndimension: 3\nsizes: 4000 4000 4000\nencoding: raw\n\n1234")
    with pytest.raises(vkvol.Error, match="garbage.nrrd"):
        vkvol.load(garbage)


def test_write_image_refuses_what_is_not_an_image_and_leaves_nothing(tmp_path):
    with pytest.raises(vkvol.InvalidArgumentError, match=r"\(h, w, 4\)"):
        vkvol.write_image(tmp_path / "x.png", np.zeros((4, 4, 3)))
    with pytest.raises(vkvol.Error):
        vkvol.write_image(tmp_path / "x.tiff", np.zeros((4, 4, 4)))
    assert not list(tmp_path.iterdir())


def test_a_closed_renderer_says_so(cloud):
    r = vkvol.Renderer()
    r.close()
    with pytest.raises(vkvol.InvalidArgumentError, match="closed"):
        r.render(cloud)


def test_an_unknown_device_is_no_device():
    with pytest.raises(vkvol.Error, match="no-such-gpu"):
        vkvol.Renderer(device="no-such-gpu")


def test_a_scene_refused_before_rendering_leaves_the_renderer_usable(renderer, cloud):
    with pytest.raises(vkvol.Error):
        renderer.render(cloud, camera={"direction": [0, 0, 0]})
    assert np.isfinite(renderer.render(cloud, size=(16, 16), slices=8)).all()
    json.dumps(renderer.last_stats)
