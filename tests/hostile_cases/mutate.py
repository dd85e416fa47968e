"""Result files and tracks made wrong on purpose (numpy and zipfile only)."""

from __future__ import annotations

import functools
import io
import json
import zipfile

import numpy as np


def arrays(result: bytes) -> dict[str, np.ndarray]:
    with np.load(io.BytesIO(result), allow_pickle=False) as z:
        return {k: np.asarray(z[k]) for k in z.files}


def npz(data: dict[str, object], allow_pickle: bool = False) -> bytes:
    """``data`` as .npz bytes (object arrays pickled when ``allow_pickle``)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        for key, value in data.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=allow_pickle)
            zf.writestr(f"{key}.npy", member.getvalue())
    return buf.getvalue()


def changed(result: bytes, **replace: object) -> bytes:
    """The result with arrays replaced (``None`` removes one)."""
    data: dict[str, object] = arrays(result)
    for key, value in replace.items():
        if value is None:
            data.pop(key, None)
        else:
            data[key] = value
    return npz(data, allow_pickle=any(np.asanyarray(v).dtype == object for v in data.values()))


def with_meta(result: bytes, edit) -> bytes:
    """The result with its meta JSON passed through ``edit`` (a dict -> anything)."""
    meta = json.loads(str(arrays(result)["meta"]))
    return changed(result, meta=np.array(json.dumps(edit(meta))))


@functools.lru_cache(maxsize=2)
def zip_bomb(result: bytes, declared: int = 1 << 30) -> bytes:
    """An .npz whose member ``t`` inflates to ``declared`` bytes of zeros (about a
    thousandth of that on disk), beside the other arrays of ``result``."""
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(header, {"descr": "<f8", "fortran_order": False,
                                                 "shape": (declared // 8,)})
    info = zipfile.ZipInfo("t.npy")
    info.compress_type = zipfile.ZIP_DEFLATED
    buf = io.BytesIO()
    chunk = b"\0" * (1 << 22)
    with zipfile.ZipFile(buf, "w", allowZip64=True) as zf:
        with zf.open(info, "w", force_zip64=True) as member:
            member.write(header.getvalue())
            for _ in range(declared // len(chunk)):
                member.write(chunk)
        for key, value in arrays(result).items():
            if key != "t":
                array = io.BytesIO()
                np.lib.format.write_array(array, value, allow_pickle=False)
                zf.writestr(f"{key}.npy", array.getvalue())
    return buf.getvalue()
