"""Renders a volume with half-angle shadows and with translucency, and saves both as PNG.

    python render_volume.py [brain.nii.gz] [-o DIR]

With a NIfTI file and nibabel installed, the file's voxels and voxel size are used (nibabel's
arrays are indexed [x, y, z], so the array is transposed to vkvol's [z, y, x], a view, not a copy);
without one, a procedural cloud is generated with numpy.
"""

import argparse
import os
import time

import numpy as np

import vkvol


def generated_volume(n: int = 128) -> vkvol.Volume:
    """Separate soft blobs: enough structure for shadows to fall from one onto another."""
    rng = np.random.default_rng(7)
    z, y, x = np.ogrid[0:n, 0:n, 0:n]
    x, y, z = (a.astype(np.float32) / (n - 1) for a in (x, y, z))
    density = np.zeros((n, n, n), np.float32)
    for _ in range(24):
        c = rng.uniform(0.2, 0.8, 3)
        r = rng.uniform(0.03, 0.08)
        density += np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / (2 * r * r))
    return vkvol.volume(density, spacing=(1.0, 1.0, 1.0), description="generated blobs")


def nifti_volume(path: str) -> vkvol.Volume:
    import nibabel  # optional: only for a NIfTI path

    img = nibabel.load(path)
    # nibabel indexes [x, y, z]; the transpose is vkvol's [z, y, x] (a view). "ras" takes the voxel
    # axes as the patient's right, anterior and superior, true of an affine with a positive
    # diagonal such as MNI's; vkvol.load reads the orientation from the header itself.
    data = np.asanyarray(img.dataobj).T
    return vkvol.volume(data, spacing=img.header.get_zooms()[:3], anatomy="ras", description=path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("nifti", nargs="?", help="a .nii or .nii.gz file (needs nibabel)")
    parser.add_argument("-o", "--output-dir", default=".", help="where the PNGs go (default: here)")
    args = parser.parse_args()

    if args.nifti:
        try:
            volume = nifti_volume(args.nifti)
        except ImportError:
            print("nibabel is not installed; reading the file with vkvol's own NIfTI reader")
            volume = vkvol.load(args.nifti)
    else:
        volume = generated_volume()
    print(f"{volume.description}: {volume.dims} voxels of {volume.dtype}, spacing {volume.spacing}")

    renderer = vkvol.Renderer()
    print(f"device: {renderer.device['name']}")
    renderer.upload(volume)
    os.makedirs(args.output_dir, exist_ok=True)
    for technique in ("half-angle", "translucent"):
        keys = {}
        if technique == "translucent":
            # A transfer function with indirect light: the default one has none (see the plan).
            keys["tf"] = vkvol.TransferFunction(
                [(0.0, (1.0, 1.0, 1.0), 0.0), (0.15, (1.0, 0.9, 0.8), 0.0), (0.5, (1.0, 0.85, 0.7), 0.08),
                 (1.0, (1.0, 0.8, 0.6), 0.3)],
                reference_length=min(volume.spacing),
                indirect={"blur_angle_deg": 20.0})
        start = time.perf_counter()
        image = renderer.render(volume, technique=technique, size=(512, 512), slices=256, **keys)
        seconds = time.perf_counter() - start
        path = os.path.join(args.output_dir, f"{technique}.png")
        vkvol.write_image(path, image)
        print(f"{technique}: {seconds:.2f} s -> {path}")


if __name__ == "__main__":
    main()
