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


def _keys(pixels):
    """Colours (..., 3) RGB or (..., 4) RGBA, uint8, as one int32 key each, 0xBBGGRR (alpha dropped).

    A C-contiguous RGBA array (what a matplotlib canvas holds) is read as one 32-bit word a pixel, which
    is several times faster than combining the channels."""
    c = np.asarray(pixels)
    if c.shape[-1] == 4 and c.dtype == np.uint8 and c.flags.c_contiguous:
        return (c.view("<u4")[..., 0] & 0xFFFFFF).astype(np.int32)
    return c[..., 0].astype(np.int32) | (c[..., 1].astype(np.int32) << 8) | (c[..., 2].astype(np.int32) << 16)


def _colours(keys):
    """Keys back to colours, shape (..., 3) int64 RGB."""
    k = np.asarray(keys, dtype=np.int64)
    return np.stack([k & 255, (k >> 8) & 255, (k >> 16) & 255], axis=-1)


class Palette:
    """The ``size`` most frequent exact colours of ``pixels`` (shape (..., 3) RGB or (..., 4) RGBA,
    uint8), and the mapping of any picture onto them (:meth:`indices`, :meth:`image`): exact for a
    colour in the palette, the nearest entry (least squares in RGB) for any other."""

    def __init__(self, pixels, size: int = 256):
        keys = _keys(pixels).ravel()
        # The colours are counted on one pixel in five (a flat colour covers thousands of pixels, so it
        # is counted all the same; a colour seen less often is an edge's and maps to its nearest), and
        # the background (a figure's corner pixel, most of its area) apart: sorting only the rest of
        # the sample is what makes this fast.
        sample = keys[::5]
        bg = keys[:1]
        rest = sample[sample != bg[0]] if keys.size else sample
        uniq, counts = np.unique(rest, return_counts=True)
        uniq = np.concatenate([bg, uniq])
        counts = np.concatenate([[sample.size - rest.size], counts])[:uniq.size]
        top = uniq[np.argsort(-counts, kind="stable")[:size]]
        self.keys = np.sort(top)
        self.colours = _colours(self.keys)  # (m, 3) int64, m <= size
        # colour key -> 1 + its palette index; 0 = not seen yet (the table's pages stay unwritten until used)
        self._lut = np.zeros(1 << 24, dtype=np.uint16)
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
            self._lut[keys[s:s + 4096]] = np.argmin(d, axis=1) + 1
        self._lut[self.keys] = np.arange(1, len(self.keys) + 1)  # exact colours: exactly themselves

    def indices(self, pixels) -> np.ndarray:
        """Palette index of every pixel of ``pixels`` (shape (..., 3) or (..., 4), uint8): shape (...),
        uint8."""
        keys = _keys(pixels)
        found = self._lut[keys]
        unseen = found == 0
        if unseen.any():
            self._learn(np.unique(keys[unseen]))
            found = self._lut[keys]
        return (found - 1).astype(np.uint8)

    def flat(self, fill: int = 256) -> list[int]:
        """The palette as Pillow's flat list [r0, g0, b0, r1, ...], padded with black to ``fill``
        entries."""
        out = self.colours.astype(np.uint8).ravel().tolist()
        return out + [0, 0, 0] * (fill - len(self.keys))

    def image(self, pixels):
        """``pixels`` (shape (h, w, 3) or (h, w, 4), uint8) as a Pillow "P" image on this palette."""
        from PIL import Image

        im = Image.fromarray(self.indices(pixels), "P")
        im.putpalette(self.flat())
        return im


def palette_png(rgba, dpi: float | None = None, text: dict | None = None) -> bytes | None:
    """A picture (shape (h, w, 4) uint8 RGBA, as a matplotlib canvas holds it) as the bytes of a PNG
    file with an exact 256-colour palette (:class:`Palette`), or None when it has see-through pixels
    (to be stored as they are). ``text``: the file's text chunks (e.g. ``{"Software": ...}``)."""
    import io

    from PIL import Image
    from PIL.PngImagePlugin import PngInfo

    rgba = np.ascontiguousarray(rgba)
    if rgba[..., 3].min() < 255:
        return None
    pal = Palette(rgba)
    out = Image.fromarray(pal.indices(rgba), "P")
    out.putpalette(pal.flat(len(pal)))
    meta = PngInfo()
    for k, v in (text or {}).items():
        meta.add_text(k, v)
    buf = io.BytesIO()
    kw = {"dpi": (dpi, dpi)} if dpi else {}
    out.save(buf, format="PNG", compress_level=6, pnginfo=meta, **kw)
    return buf.getvalue()
