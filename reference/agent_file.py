"""The container of an agent file: a zip of ``.npy`` members read with every size checked first, and the atomic write.

:func:`read_bytes` reads a regular file or a binary stream, :func:`members`
reads the zip directory and each member's ``.npy`` header (with
``numpy.lib.format.read_magic`` and ``read_array_header_1_0`` /
``read_array_header_2_0``) and checks that the data the header declares is
exactly what the member holds, and :func:`array` then reads a member's
data: nothing is allocated in proportion to a size the file declares
before that size is found in the file (AG-12a, AG-12b).  :func:`replace`
writes a file atomically (AG-12f).  Every refusal is an
:class:`AgentFileError`, a :class:`~xol.SpecError` that names the field.
Spec: ``spec/learners.md`` AG-12a, AG-12b, AG-12f; the format itself is
:mod:`xol.persist`'s.
"""

from __future__ import annotations

import io
import math
import os
import re
import secrets
import stat
import zipfile
from collections.abc import Callable
from typing import IO, Any, NamedTuple

import numpy as np
from numpy.lib import format as npy

from .errors import SpecError

__all__ = ["AgentFileError", "Member", "read_bytes", "members", "array", "replace"]

#: The largest ``.npy`` header read (numpy's own default for untrusted headers).
_MAX_HEADER = 10_000
_MEMBER = re.compile(r"(meta|table/[A-Za-z_][A-Za-z0-9_]*)\.npy")
#: The exceptions that the zip and ``.npy`` readers raise on a damaged file (AG-12b).
_DAMAGE = (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, EOFError, ValueError, TypeError, OverflowError)


class AgentFileError(SpecError):
    """An agent file is refused: damaged, not in the format, or holding an impossible agent (AG-12a .. AG-12f).

    Parameters
    ----------
    clause : str
    field : str
        Where in the file: ``"zip"``, ``"meta.rows"``, ``"table/n"``, ...
    message : str
    value : object, optional

    Attributes
    ----------
    field : str
    """

    def __init__(self, clause: str, field: str, message: str, value: Any = None, *, has_value: bool = True) -> None:
        self.field = field
        super().__init__(clause, f"{field}: {message}", value, has_value=has_value)


class Member(NamedTuple):
    """A member of the archive whose ``.npy`` header has been read and checked (its data not yet read)."""

    archive: zipfile.ZipFile
    info: zipfile.ZipInfo
    dtype: np.dtype
    shape: tuple
    fortran: bool


def read_bytes(file: Any) -> bytes:
    """All the bytes of ``file``: a regular file's at a path, or what a binary file object reads (AG-12b)."""
    if isinstance(file, (str, bytes, os.PathLike)):
        try:
            with open(file, "rb") as f:
                if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
                    raise AgentFileError("AG-12b", "file", "must be a regular file", os.fsdecode(file))
                return f.read()
        except OSError as e:
            raise AgentFileError("AG-12b", "file", f"cannot be read ({e.strerror or e})", os.fsdecode(file)) from None
    read = getattr(file, "read", None)
    if not callable(read):
        raise AgentFileError("AG-12b", "file", "must be a path or a binary file", file)
    data = read()
    if not isinstance(data, bytes):
        raise AgentFileError("AG-12b", "file", "must be opened in binary mode", type(data))
    return data


def members(data: bytes) -> dict[str, Member]:
    """Every member's name (without ``.npy``) and ``.npy`` header, checked against its size, no data read."""
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
        infos = archive.infolist()
    except _DAMAGE as e:
        raise AgentFileError("AG-12b", "zip", f"not a zip archive ({e})", has_value=False) from None
    found: dict[str, Member] = {}
    for info in infos:
        if not isinstance(info.filename, str) or not _MEMBER.fullmatch(info.filename):
            raise AgentFileError("AG-12b", "zip", "a member is not meta.npy or table/<name>.npy", info.filename)
        name = where = info.filename[: -len(".npy")]  # fields are named as meta names them: table/<name>
        if name in found:
            raise AgentFileError("AG-12b", where, "the member appears twice", has_value=False)
        if info.compress_type != zipfile.ZIP_STORED or info.flag_bits & 0x1 or info.file_size != info.compress_size:
            raise AgentFileError("AG-12b", where, "members must be stored, neither compressed nor encrypted")
        if info.file_size > len(data):
            raise AgentFileError("AG-12b", where, "the member is larger than the file", info.file_size)
        try:
            with archive.open(info) as f:
                version = npy.read_magic(f)
                if version == (1, 0):
                    shape, fortran, dtype = npy.read_array_header_1_0(f, max_header_size=_MAX_HEADER)
                elif version == (2, 0):
                    shape, fortran, dtype = npy.read_array_header_2_0(f, max_header_size=_MAX_HEADER)
                else:
                    raise AgentFileError("AG-12b", where, "the .npy version must be 1.0 or 2.0", version)
                offset = f.tell()
        except _DAMAGE as e:
            raise AgentFileError("AG-12b", where, f"not a .npy member ({e})", has_value=False) from None
        if not (isinstance(shape, tuple) and all(type(d) is int and d >= 0 for d in shape)):
            raise AgentFileError("AG-12b", where, "the shape must be a tuple of whole numbers", shape)
        if dtype.hasobject or dtype.fields is not None or dtype.subdtype is not None:
            raise AgentFileError("AG-12b", where, "the dtype must be a plain number or string", dtype)
        if info.file_size - offset != math.prod(shape) * dtype.itemsize:
            raise AgentFileError("AG-12b", where, "the data size does not match the header's shape and dtype", shape)
        found[name] = Member(archive, info, dtype, shape, bool(fortran))
    return found


def array(member: Member, where: str) -> np.ndarray:
    """The array of a member whose header :func:`members` checked (the CRC is checked as it is read)."""
    archive, info, dtype, shape, fortran = member
    size = math.prod(shape) * dtype.itemsize
    try:
        with archive.open(info) as f:
            f.seek(info.file_size - size)
            raw = f.read(size)
            f.read(1)  # at the end: the CRC is checked
    except _DAMAGE as e:
        raise AgentFileError("AG-12b", where, f"the member is damaged ({e})", has_value=False) from None
    if len(raw) != size:  # pragma: no cover - zipfile raises first
        raise AgentFileError("AG-12b", where, "the member is truncated", has_value=False)
    return np.frombuffer(raw, dtype=dtype).reshape(shape, order="F" if fortran else "C")


def replace(path: str | bytes, write: Callable[[IO[bytes]], None]) -> None:
    """Write a new file at ``path`` with ``write`` atomically: temporary file, fsync, rename, fsync (AG-12f)."""
    path = os.fsdecode(path)
    folder, name = os.path.split(path)
    folder = folder or "."
    try:
        mode = stat.S_IMODE(os.stat(path).st_mode)  # keep the old file's permissions (a private file stays private)
    except OSError:
        mode = None
    while True:
        tmp = os.path.join(folder, f".{name[:200]}.{secrets.token_hex(6)}.tmp")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
            break
        except FileExistsError:  # pragma: no cover - a 48-bit name taken
            continue
    try:
        with os.fdopen(fd, "wb") as f:
            if mode is not None and hasattr(os, "fchmod"):
                os.fchmod(f.fileno(), mode)
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    try:  # make the rename itself durable; not every system can open a folder
        dfd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:  # pragma: no cover - Windows
        return
    try:
        os.fsync(dfd)
    except OSError:  # pragma: no cover - a file system that cannot sync folders
        pass
    finally:
        os.close(dfd)
