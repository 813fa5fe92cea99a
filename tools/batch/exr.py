"""A reader for the scanline OpenEXR files that rendertool writes, and a hash of their pixels.

Debian 12 has no Python binding of OpenEXR, and the batch tools need only what rendertool writes: scanline
images, HALF or FLOAT channels, NO, ZIPS or ZIP compression (engine/io/exr_image.cpp uses ZIP). The format
is the OpenEXR file layout document's: magic 20000630, version 2, attributes up to an empty name, a table of
chunk offsets, then chunks of (y, byte count, data). ZIP data is zlib-deflated after two reversible steps
that this undoes: bytes split into even and odd halves, then each byte stored as a difference + 128 from
the one before. Anything else (tiles, deep data, PIZ, ...) is refused with a sentence that names it.

The file's own bytes cannot tell equal images apart: rendertool stores its options and timings in the
header. `pixel_hash` hashes only the decoded channels.
"""
import hashlib
import struct
import zlib

import numpy as np

_MAGIC = 20000630
_COMPRESSION_NAMES = {0: "NO", 1: "RLE", 2: "ZIPS", 3: "ZIP", 4: "PIZ", 5: "PXR24", 6: "B44", 7: "B44A",
                      8: "DWAA", 9: "DWAB"}
_LINES_PER_CHUNK = {0: 1, 2: 1, 3: 16}
_PIXEL_TYPES = {1: np.dtype("<f2"), 2: np.dtype("<f4"), 0: np.dtype("<u4")}


class ExrError(ValueError):
    pass


class Image:
    def __init__(self, width, height, channels, attributes):
        self.width, self.height = width, height
        self.channels = channels  # name -> float32 array (height, width)
        self.attributes = attributes  # name -> (type, raw bytes)

    def rgb(self):
        """(height, width, 3) float32 of R, G, B (a missing channel reads 0)."""
        zero = np.zeros((self.height, self.width), np.float32)
        return np.stack([self.channels.get(c, zero) for c in "RGB"], axis=-1)

    def string_attribute(self, name):
        kind, raw = self.attributes.get(name, (None, b""))
        return raw.decode("utf-8", "replace") if kind == "string" else None


def _read_name(data, offset):
    end = data.index(b"\0", offset)
    return data[offset:end].decode("latin-1"), end + 1


def _channels(raw):
    channels, offset = [], 0
    while raw[offset] != 0:
        name, offset = _read_name(raw, offset)
        pixel_type, _linear, x_sampling, y_sampling = struct.unpack_from("<iB3xii", raw, offset)
        offset += 16
        if (x_sampling, y_sampling) != (1, 1):
            raise ExrError(f"channel {name} is subsampled ({x_sampling}x{y_sampling}), which is not supported")
        if pixel_type not in _PIXEL_TYPES:
            raise ExrError(f"channel {name} has unknown pixel type {pixel_type}")
        channels.append((name, _PIXEL_TYPES[pixel_type]))
    return sorted(channels)  # the file stores them by name; so does each scanline


def _unzip(data, expected):
    stored = np.frombuffer(zlib.decompress(data), np.uint8)
    if stored.size != expected:
        raise ExrError(f"a ZIP chunk inflates to {stored.size} bytes, not {expected}")
    # Undo the predictor (each byte is stored as the difference from the previous one, plus 128) ...
    raw = _undo_predictor(stored)
    # ... then the split into the even bytes (first half) and the odd bytes (second half).
    half = (raw.size + 1) // 2
    out = np.empty_like(raw)
    out[0::2] = raw[:half]
    out[1::2] = raw[half:]
    return out.tobytes()


def _undo_predictor(stored):
    # t[0] = s[0]; t[i] = t[i-1] + s[i] - 128 (mod 256): a running sum, taken modulo 256.
    values = stored.astype(np.int64)
    values[1:] -= 128
    return (np.cumsum(values) % 256).astype(np.uint8)


def read(path):
    with open(path, "rb") as f:
        data = f.read()
    try:
        return _parse(data)
    except (ExrError, struct.error, zlib.error, IndexError, ValueError) as error:
        raise ExrError(f"{path}: {error}") from None


def _parse(data):
    magic, version = struct.unpack_from("<ii", data, 0)
    if magic != _MAGIC:
        raise ExrError("not an OpenEXR file (bad magic number)")
    flags = version >> 8
    if version & 0xFF != 2 or flags & 0x2:
        raise ExrError("tiled images are not supported" if flags & 0x2 else f"unknown EXR version {version & 0xFF}")
    if flags & 0x18:
        raise ExrError("multi-part or deep images are not supported")
    offset, attributes = 8, {}
    while data[offset] != 0:
        name, offset = _read_name(data, offset)
        kind, offset = _read_name(data, offset)
        (size,) = struct.unpack_from("<i", data, offset)
        offset += 4
        attributes[name] = (kind, data[offset:offset + size])
        offset += size
    offset += 1
    for required in ("channels", "compression", "dataWindow"):
        if required not in attributes:
            raise ExrError(f"the header has no {required} attribute")
    channels = _channels(attributes["channels"][1])
    compression = attributes["compression"][1][0]
    if compression not in _LINES_PER_CHUNK:
        raise ExrError(f"{_COMPRESSION_NAMES.get(compression, compression)} compression is not supported")
    x_min, y_min, x_max, y_max = struct.unpack("<4i", attributes["dataWindow"][1])
    width, height = x_max - x_min + 1, y_max - y_min + 1
    lines_per_chunk = _LINES_PER_CHUNK[compression]
    chunks = (height + lines_per_chunk - 1) // lines_per_chunk
    offsets = struct.unpack_from(f"<{chunks}Q", data, offset)
    planes = {name: np.empty((height, width), np.float32) for name, _ in channels}
    line_bytes = sum(width * dtype.itemsize for _, dtype in channels)
    for chunk_offset in offsets:
        y, size = struct.unpack_from("<ii", data, chunk_offset)
        row = y - y_min
        lines = min(lines_per_chunk, height - row)
        payload = data[chunk_offset + 8:chunk_offset + 8 + size]
        expected = lines * line_bytes
        block = payload if compression == 0 or size == expected else _unzip(payload, expected)
        position = 0
        for line in range(lines):
            for name, dtype in channels:
                count = width * dtype.itemsize
                planes[name][row + line] = np.frombuffer(block, dtype, width, position).astype(np.float32)
                position += count
    return Image(width, height, planes, attributes)


def pixel_hash(image):
    """sha256 of the size, the channel names and each channel's float32 pixels, in name order."""
    h = hashlib.sha256(f"{image.width}x{image.height}".encode())
    for name in sorted(image.channels):
        h.update(name.encode() + b"\0")
        h.update(np.ascontiguousarray(image.channels[name], "<f4").tobytes())
    return h.hexdigest()
