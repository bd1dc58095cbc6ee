"""
Images for homes: a PGM (P2/P5) reader and writer, and PNG & co. through Pillow.

Arrays are in image order: row 0 is the top row of the picture (map_server convention);
callers flip to the map's y-up order.
"""

import pathlib
from typing import Union

import numpy as np

PathLike = Union[str, pathlib.Path]
PGM_SUFFIXES = ('.pgm', '.pnm')


class ImageFormatError(ValueError):
    """An image that cannot be read; the message names the file and the problem."""


def read_image(path: PathLike, rgba: bool = False,
               palette: bool = False) -> tuple[np.ndarray, int]:
    """
    Read an image as ``(pixels, maxval)``.

    :param rgba: return (H, W, 4) RGBA samples (grey images are expanded) instead of grey
        (H, W) or colour (H, W, 3) samples; alpha is ``maxval`` where the image has none.
    :param palette: return the palette indices of a palette image instead of its colours.
    :returns: integer samples in image order (row 0 at the top) and the sample maximum
        (255 for 8-bit images).
    :raises FileNotFoundError: if the file does not exist.
    :raises ImageFormatError: naming the file and what is wrong with it.
    """
    path = pathlib.Path(path)
    if not path.exists():
        raise FileNotFoundError(str(path))
    if path.suffix.lower() in PGM_SUFFIXES or _magic(path) in (b'P2', b'P5'):
        pixels, maxval = read_pgm(path)
    else:
        pixels, maxval = _read_pillow(path, palette)
    if rgba:
        if pixels.ndim == 2:
            pixels = np.stack([pixels] * 3 + [np.full_like(pixels, maxval)], axis=2)
        elif pixels.shape[2] == 3:
            alpha = np.full(pixels.shape[:2] + (1,), maxval, dtype=pixels.dtype)
            pixels = np.concatenate([pixels, alpha], axis=2)
    elif pixels.ndim == 3 and pixels.shape[2] == 4:
        pixels = pixels[:, :, :3]
    return pixels, maxval


def white_mask(rgba: np.ndarray, threshold: int, maxval: int = 255) -> np.ndarray:
    """
    Return where every colour channel is >= ``threshold`` (on a 0-255 scale) and alpha is.

    ``rgba`` is (H, W, 4) with samples up to ``maxval``.
    """
    scaled = rgba.astype(np.float64) * (255.0 / maxval)
    colour = (scaled[:, :, :3] >= threshold).all(axis=2)
    return colour & (scaled[:, :, 3] >= 128)


def read_pgm(path: PathLike) -> tuple[np.ndarray, int]:
    """
    Read a plain (P2) or binary (P5) PGM file.

    :returns: (H, W) samples, row 0 at the top, and maxval.
    :raises ImageFormatError: naming the file and, for bad samples, the pixel.
    """
    path = pathlib.Path(path)
    data = path.read_bytes()
    name = path.name
    if data[:2] not in (b'P2', b'P5'):
        raise ImageFormatError(f'{name}: not a PGM file (expected magic P2 or P5, got '
                               f'{data[:2]!r})')
    fields = []
    pos = 2
    while len(fields) < 3:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b'#':
            while pos < len(data) and data[pos:pos + 1] not in (b'\n', b'\r'):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace() and data[pos:pos + 1] != b'#':
            pos += 1
        if start == pos:
            raise ImageFormatError(f'{name}: truncated header (expected width, height, '
                                   f'maxval)')
        token = data[start:pos]
        if not token.isdigit():
            raise ImageFormatError(f'{name}: header value {token.decode(errors="replace")!r} '
                                   f'is not a positive integer')
        fields.append(int(token))
    width, height, maxval = fields
    if width < 1 or height < 1 or not 1 <= maxval <= 65535:
        raise ImageFormatError(f'{name}: bad header {width}x{height} maxval {maxval} '
                               f'(width, height >= 1, maxval 1..65535)')
    count = width * height
    if data[:2] == b'P5':
        pos += 1  # the single whitespace after maxval
        dtype = np.dtype('>u2') if maxval > 255 else np.dtype('u1')
        raw = data[pos:pos + count * dtype.itemsize]
        if len(raw) < count * dtype.itemsize:
            raise ImageFormatError(f'{name}: truncated: {width}x{height} needs '
                                   f'{count * dtype.itemsize} bytes of pixels, found '
                                   f'{len(raw)}')
        pixels = np.frombuffer(raw, dtype=dtype).astype(np.int64)
    else:
        tokens = []
        for line in data[pos:].splitlines():
            tokens.extend(line.split(b'#', 1)[0].split())
        if len(tokens) < count:
            raise ImageFormatError(f'{name}: truncated: {width}x{height} needs {count} '
                                   f'samples, found {len(tokens)}')
        try:
            pixels = np.array([int(token) for token in tokens[:count]], dtype=np.int64)
        except ValueError:
            bad = next(i for i, t in enumerate(tokens[:count]) if not t.isdigit())
            raise ImageFormatError(f'{name}: pixel (column {bad % width}, row {bad // width}):'
                                   f' {tokens[bad].decode(errors="replace")!r} is not an '
                                   f'integer') from None
    pixels = pixels.reshape(height, width)
    if pixels.max() > maxval:
        row, column = np.argwhere(pixels > maxval)[0]
        raise ImageFormatError(f'{name}: pixel (column {column}, row {row}): value '
                               f'{pixels[row, column]} exceeds maxval {maxval}')
    return pixels, maxval


def write_pgm(path: PathLike, pixels: np.ndarray, plain: bool = False) -> None:
    """Write (H, W) samples 0-255 (row 0 at the top) as a binary P5 (or plain P2) PGM."""
    pixels = np.asarray(pixels)
    if pixels.ndim != 2 or pixels.min(initial=0) < 0 or pixels.max(initial=0) > 255:
        raise ValueError('write_pgm: expected a 2-D array of values 0..255')
    height, width = pixels.shape
    if plain:
        body = '\n'.join(' '.join(str(int(v)) for v in row) for row in pixels)
        pathlib.Path(path).write_text(f'P2\n{width} {height}\n255\n{body}\n')
    else:
        header = f'P5\n{width} {height}\n255\n'.encode()
        pathlib.Path(path).write_bytes(header + pixels.astype(np.uint8).tobytes())


def _magic(path: pathlib.Path) -> bytes:
    with open(path, 'rb') as stream:
        return stream.read(2)


def _read_pillow(path: pathlib.Path, palette: bool) -> tuple[np.ndarray, int]:
    from PIL import Image, UnidentifiedImageError
    try:
        with Image.open(path) as image:
            image.load()
            mode = image.mode
            if mode == 'P' and palette:
                return np.asarray(image, dtype=np.int64), 255
            if mode in ('I;16', 'I;16B', 'I;16L', 'I'):
                pixels = np.asarray(image, dtype=np.int64)
                return pixels, 65535 if pixels.max(initial=0) > 255 else 255
            if mode in ('1', 'L'):
                return np.asarray(image.convert('L'), dtype=np.int64), 255
            if mode in ('LA', 'PA', 'RGBA', 'P') or 'transparency' in image.info:
                return np.asarray(image.convert('RGBA'), dtype=np.int64), 255
            return np.asarray(image.convert('RGB'), dtype=np.int64), 255
    except UnidentifiedImageError:
        raise ImageFormatError(f'{path.name}: not an image Pillow can read (PNG, BMP, JPEG, '
                               f'…) nor a PGM') from None
    except OSError as error:
        raise ImageFormatError(f'{path.name}: cannot read image: {error}') from None
