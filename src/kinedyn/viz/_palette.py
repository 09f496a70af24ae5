"""An exact 256-colour palette for figures (numpy and Pillow only), for small PNG and GIF files.

A matplotlib figure is mostly a few flat colours (background, panes, lines, text) and the antialiased
edges between them, so 256 colours lose nothing the eye sees: the most frequent colours of the picture
keep their exact values, and every other colour (an edge pixel) goes to its nearest palette entry.
Pillow's own quantizers move flat colours (its fast octree turns the 3-D panes' light grey into white;
its palette lookup turns white into 252-grey), which is why this is written out here.

A PNG stored this way is 3 to 4 times smaller (one byte a pixel instead of four, which also compresses
better); a GIF is a palette image already.
"""

from __future__ import annotations

import numpy as np


def _keys(rgb):
    """Colours (..., 3) uint8 as one int32 each, 0xRRGGBB."""
    c = np.asarray(rgb)
    return (c[..., 0].astype(np.int32) << 16) | (c[..., 1].astype(np.int32) << 8) | c[..., 2]


def _colours(keys):
    k = np.asarray(keys, dtype=np.int64)
    return np.stack([(k >> 16) & 255, (k >> 8) & 255, k & 255], axis=-1)


class Palette:
    """The ``size`` most frequent exact colours of ``rgb`` (shape (..., 3), uint8), and the mapping of
    any picture onto them (:meth:`indices`, :meth:`image`): exact for a colour in the palette, the
    nearest entry (least squares in RGB) for any other."""

    def __init__(self, rgb, size: int = 256):
        keys = _keys(rgb).ravel()
        # The background (a figure's corner pixel, most of its area) is counted apart: sorting only
        # the rest is several times faster.
        bg = keys[:1]
        rest = keys[keys != bg[0]] if keys.size else keys
        uniq, counts = np.unique(rest, return_counts=True)
        uniq = np.concatenate([bg, uniq])
        counts = np.concatenate([[keys.size - rest.size], counts])[:uniq.size]
        top = uniq[np.argsort(-counts, kind="stable")[:size]]
        self.keys = np.sort(top)
        self.colours = _colours(self.keys)  # (m, 3) int64, m <= size
        self._lut = np.zeros(1 << 24, dtype=np.uint8)  # colour -> palette index (zero pages until used)
        self._known = np.zeros(1 << 24, dtype=bool)
        self._learn(uniq)

    def __len__(self) -> int:
        return len(self.keys)

    def _learn(self, keys) -> None:
        """Map the colours ``keys`` (unique int32 keys) to their palette index."""
        keys = np.asarray(keys)
        p = self.colours.astype(float)
        for s in range(0, keys.size, 4096):
            c = _colours(keys[s:s + 4096]).astype(float)
            # |c - p|^2 = |c|^2 - 2 c.p + |p|^2, exact in float64 for 8-bit colours
            d = (c * c).sum(1)[:, None] - 2.0 * c @ p.T + (p * p).sum(1)[None]
            self._lut[keys[s:s + 4096]] = np.argmin(d, axis=1)
        self._lut[self.keys] = np.arange(len(self.keys))  # exact colours: exactly themselves
        self._known[keys] = True

    def indices(self, rgb) -> np.ndarray:
        """Palette index of every pixel of ``rgb`` (shape (..., 3) uint8): shape (...), uint8."""
        keys = _keys(rgb)
        new = keys[~self._known[keys]]
        if new.size:
            self._learn(np.unique(new))
        return self._lut[keys]

    def flat(self, fill: int = 256) -> list[int]:
        """The palette as Pillow's flat list [r0, g0, b0, r1, ...], padded with black to ``fill``
        entries."""
        out = self.colours.astype(np.uint8).ravel().tolist()
        return out + [0, 0, 0] * (fill - len(self.keys))

    def image(self, rgb):
        """``rgb`` (shape (h, w, 3) uint8) as a Pillow "P" image on this palette."""
        from PIL import Image

        im = Image.fromarray(self.indices(rgb), "P")
        im.putpalette(self.flat())
        return im


def palette_png(data: bytes, dpi: float | None = None) -> bytes | None:
    """A PNG file (its bytes) re-stored with an exact 256-colour palette (:class:`Palette`), or None
    when the picture has see-through pixels (those are kept as they are)."""
    import io

    from PIL import Image

    with Image.open(io.BytesIO(data)) as im:
        im.load()
        if im.mode == "RGBA":
            alpha = np.asarray(im.getchannel("A"))
            if alpha.min() < 255:
                return None
        rgb = np.asarray(im.convert("RGB"))
        info = {k: v for k, v in im.info.items() if isinstance(v, str)}
    pal = Palette(rgb)
    out = Image.fromarray(pal.indices(rgb), "P")
    out.putpalette(pal.flat(len(pal)))
    from PIL.PngImagePlugin import PngInfo

    meta = PngInfo()
    for k, v in info.items():
        meta.add_text(k, v)
    buf = io.BytesIO()
    kw = {"dpi": (dpi, dpi)} if dpi else {}
    out.save(buf, format="PNG", compress_level=6, pnginfo=meta, **kw)
    return buf.getvalue()
