"""Arrays are read where they lie, renders allocate nothing that stays, and the GIL is released."""

import threading
import time

import numpy as np
import pytest

import vkvol
from conftest import memory_kib, reset_peak

MIB = 1024 * 1024


def volume_texture_bytes(renderer, volume):
    plan = renderer.plan(volume, technique="view-aligned", size=(16, 16), slices=8)
    return sum(b["bytes"] for b in plan["buffers"] if b["name"] == "volume")


@pytest.mark.parametrize("dtype", ["float32", "uint16", "int16", "uint8"])
def test_uploading_a_256_cubed_array_makes_no_host_copy(dtype):
    r = vkvol.Renderer()
    r.upload(np.ones((8, 8, 8), np.float32))  # the device and its pipelines, before measuring
    array = np.zeros((256, 256, 256), dtype)
    array[64:192, 64:192, 64:192] = 100
    before_kib = memory_kib("VmRSS")
    reset_peak()
    v = r.upload(array)
    peak_kib = memory_kib("VmHWM") - before_kib
    assert v.array is array and v.dtype == dtype
    # On a CPU driver the device's texture is host memory too, so it is subtracted; what remains is
    # the staging the slabs pass through (16 MiB) and the upload's bookkeeping. A binding that
    # copied the array (or converted it to float) would add at least the array's own size.
    texture = volume_texture_bytes(r, v)
    host_extra = peak_kib * 1024 - (texture if r.device["type"] == "cpu" else 0)
    print(f"{dtype}: array {array.nbytes / MIB:.0f} MiB, peak RSS +{peak_kib / 1024:.1f} MiB, "
          f"texture {texture / MIB:.0f} MiB, host overhead {host_extra / MIB:.1f} MiB")
    assert host_extra < 0.4 * array.nbytes
    assert host_extra < 20 * MIB
    r.close()


def test_strided_and_flipped_arrays_render_as_their_copies(renderer, cloud):
    copy = renderer.render(np.ascontiguousarray(cloud[::-1, :, ::2]), size=(64, 64), slices=32)
    view = cloud[::-1, :, ::2]
    assert not view.flags.c_contiguous
    v = vkvol.volume(view)
    assert np.shares_memory(v.array, cloud)
    assert np.array_equal(renderer.render(v, size=(64, 64), slices=32), copy)
    fortran = np.asfortranarray(cloud)
    assert np.array_equal(renderer.render(fortran, size=(64, 64), slices=32),
                          renderer.render(cloud, size=(64, 64), slices=32))


def test_a_hundred_renders_keep_memory_flat(renderer, cloud):
    v = renderer.upload(cloud)
    for _ in range(10):
        renderer.render(v, size=(96, 96), slices=32)
    start_kib = memory_kib("VmRSS")
    for _ in range(100):
        image = renderer.render(v, size=(96, 96), slices=32)
        del image
    growth_kib = memory_kib("VmRSS") - start_kib
    print(f"RSS after 100 renders: {growth_kib / 1024:+.1f} MiB")
    assert growth_kib < 8 * 1024


def test_renderers_can_be_created_and_dropped_repeatedly(cloud):
    sizes = []
    for k in range(8):
        r = vkvol.Renderer()
        image = r.render(cloud, size=(32, 32), slices=16)
        assert np.isfinite(image).all()
        if k % 2:
            r.close()  # explicit release, and release by collection, alternately
        del r
        sizes.append(memory_kib("VmRSS"))
    # The first few settle the driver's caches; after that a renderer leaves nothing behind.
    print(f"RSS after each renderer (MiB): {[s // 1024 for s in sizes]}")
    assert sizes[-1] - sizes[3] < 16 * 1024


def test_two_threads_render_with_two_renderers_and_the_gil_is_released(cloud):
    expected = vkvol.Renderer().render(cloud, size=(128, 128), slices=128, technique="half-angle")
    results = {}
    errors = []

    def work(name):
        try:
            r = vkvol.Renderer()
            results[name] = [r.render(cloud, size=(128, 128), slices=128, technique="half-angle") for _ in range(3)]
        except Exception as e:  # reported by the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    # Python code runs while both render: the engine does not hold the GIL.
    ticks = 0
    while any(t.is_alive() for t in threads):
        ticks += 1
        time.sleep(0.001)
    for t in threads:
        t.join()
    assert not errors, errors
    assert ticks > 20
    for name in ("a", "b"):
        for image in results[name]:
            assert np.array_equal(image, expected)


def test_one_renderer_shared_by_threads_takes_turns(renderer, cloud):
    v = vkvol.volume(cloud)
    expected = renderer.render(v, size=(64, 64), slices=32)
    out = []
    threads = [threading.Thread(target=lambda: out.append(renderer.render(v, size=(64, 64), slices=32)))
               for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(out) == 4 and all(np.array_equal(o, expected) for o in out)
