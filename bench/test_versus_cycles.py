#!/usr/bin/env python3
"""Checks bench/versus_cycles.py's arithmetic and its EXR reader (not part of the test suite):

    python3 bench/test_versus_cycles.py      # numpy needed (Debian's python3 has it)
"""
import os
import struct
import sys
import tempfile
import unittest
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import versus_cycles as vc  # noqa: E402


def zip_predict(raw):
    """OpenEXR's ZIP preprocessing, forward: even-indexed bytes, then odd ones, then deltas + 128."""
    b = np.frombuffer(raw, np.uint8)
    t = np.concatenate([b[0::2], b[1::2]])
    d = t.copy()
    d[1:] = t[1:] - t[:-1] + np.uint8(128)
    return d.tobytes()


def exr_bytes(image, compression, pixel_type):
    """A scanline EXR of a (height, width, 3) image: channels B, G, R (the file's sorted order)."""
    height, width, _ = image.shape
    dtype, size = {1: ("<f2", 2), 2: ("<f4", 4)}[pixel_type]

    def attribute(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", pixel_type, 0, 1, 1) for c in "BGR") + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + attribute("channels", "chlist", chlist) +
              attribute("compression", "compression", bytes([compression])) + attribute("dataWindow", "box2i", box) +
              attribute("displayWindow", "box2i", box) + attribute("lineOrder", "lineOrder", b"\0") +
              attribute("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              attribute("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    lines = {0: 1, 3: 16}[compression]
    chunks = []
    for y in range(0, height, lines):
        raw = b"".join(image[line, :, c].astype(dtype).tobytes()
                       for line in range(y, min(height, y + lines)) for c in (2, 1, 0))
        if compression == 3:
            packed = zlib.compress(zip_predict(raw))
            if len(packed) >= len(raw):
                packed = raw
        else:
            packed = raw
        chunks.append(struct.pack("<ii", y, len(packed)) + packed)
    offsets, at = [], len(header) + 8 * len(chunks)
    for c in chunks:
        offsets.append(at)
        at += len(c)
    return header + struct.pack("<%dQ" % len(chunks), *offsets) + b"".join(chunks)


class Arithmetic(unittest.TestCase):
    def test_rmse_over_all_pixels_and_channels(self):
        a = np.zeros((2, 2, 3))
        b = np.zeros((2, 2, 3))
        b[0, 0, 0] = 1.2  # one value of twelve: mean square 1.44 / 12
        self.assertAlmostEqual(vc.rmse(a, b), np.sqrt(0.12))
        self.assertEqual(vc.rmse(b, b), 0.0)

    def test_efficiency(self):
        self.assertAlmostEqual(vc.efficiency(0.1, 2.0), 50.0)
        # half the error in four times the time: the same efficiency
        self.assertAlmostEqual(vc.efficiency(0.05, 8.0), vc.efficiency(0.1, 2.0))

    def test_median(self):
        self.assertEqual(vc.median([3, 1, 2]), 2)
        self.assertEqual(vc.median([4, 1, 3, 2]), 2.5)

    def test_block_means(self):
        image = np.arange(4 * 4 * 3, dtype=float).reshape(4, 4, 3)
        means = vc.block_means(image, 2)
        self.assertEqual(means.shape, (2, 2, 3))
        self.assertAlmostEqual(means[0, 0, 0], image[:2, :2, 0].mean())

    def test_blender_time(self):
        log = ("Fra:1 Mem:10M | Time:00:04.60 | Mem:1.01M | Scene, ViewLayer | Sample 16/16\n"
               "Fra:1 Mem:10M | Time:01:04.61 | Mem:1.01M, Peak:1.01M | Scene, ViewLayer | Finished\n")
        self.assertAlmostEqual(vc.parse_blender_time(log), 64.61)
        self.assertAlmostEqual(vc.parse_blender_time("Fra:1 | Time:1:00:02.50 | Finished"), 3602.5)
        self.assertIsNone(vc.parse_blender_time("Fra:1 | Time:00:01.00 | Sample 1/4"))


class ClosedForm(unittest.TestCase):
    def square(self, half, height):
        return np.array([[-half, height, -half], [half, height, -half], [half, height, half], [-half, height, half]])

    def test_lambert_irradiance_limits(self):
        point, up = np.zeros((1, 3)), np.array([0.0, 1.0, 0.0])
        # a light filling the hemisphere: E = pi L
        self.assertAlmostEqual(vc.lambert_irradiance(point, up, self.square(1e5, 1.0))[0], np.pi, places=4)
        # a small one straight above: E = L A / h^2
        self.assertAlmostEqual(vc.lambert_irradiance(point, up, self.square(0.01, 10.0))[0], 4e-4 / 100, places=9)

    def test_camera_rays_look_along_the_toml_camera(self):
        origin, d = vc.camera_rays(4, 1)
        self.assertEqual(d.shape, (4, 4, 3))
        centre = d[1:3, 1:3].mean(axis=(0, 1))
        np.testing.assert_allclose(centre / np.linalg.norm(centre), [0, 0, 1], atol=1e-12)
        self.assertGreater(d[0, 0, 1], 0)  # the first row looks up
        self.assertGreater(d[0, 0, 0], 0)  # the first column is +x: right = forward x up = -x


class Exr(unittest.TestCase):
    def round_trip(self, compression, pixel_type, height=37):
        rng = np.random.default_rng(1)
        image = rng.random((height, 5, 3)) * 20
        image[0, 0] = 0  # runs of equal bytes
        expected = image.astype(np.float16 if pixel_type == 1 else np.float32).astype(float)
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "t.exr")
            with open(path, "wb") as f:
                f.write(exr_bytes(image, compression, pixel_type))
            np.testing.assert_array_equal(vc.read_exr(path), expected)

    def test_none_float(self):
        self.round_trip(0, 2)

    def test_zip_float(self):
        self.round_trip(3, 2)

    def test_zip_half(self):
        self.round_trip(3, 1)

    def test_zip_stored_raw_when_it_does_not_shrink(self):
        self.round_trip(3, 2, height=1)

    def test_unpredict_inverts_predict(self):
        raw = bytes(range(256)) * 3 + b"\x07"
        self.assertEqual(vc._zip_unpredict(zip_predict(raw)), raw)


class Png(unittest.TestCase):
    def test_srgb_and_png(self):
        rgb = np.array([[[0.0, 0.5, 1.0], [2.0, -1.0, 0.0031308]]])
        b = vc.srgb_bytes(rgb)
        self.assertEqual(b.tolist(), [[[0, 188, 255], [255, 0, 10]]])
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "t.png")
            vc.write_png(path, b)
            with open(path, "rb") as f:
                data = f.read()
        self.assertTrue(data.startswith(b"\x89PNG\r\n\x1a\n"))
        idat = data.index(b"IDAT")
        length = struct.unpack(">I", data[idat - 4:idat])[0]
        self.assertEqual(zlib.decompress(data[idat + 4:idat + 4 + length]), b"\0" + b.tobytes())


if __name__ == "__main__":
    unittest.main()
