"""The on-disk sweep store: a Zarr (format 3) directory written one chunk region at a time, with
a checksum per chunk, an exclusive lock, and safe creation, replacement and NetCDF export.

Layout: every variable of :func:`~magswim.sweeps.storage.variable_specs` is a Zarr array of the
grid's shape, chunked as the sweep's chunks (:func:`~magswim.sweeps.grid.chunk_shape`), so a
finished chunk is written as its own region: the total I/O is O(N) and the writer holds one
chunk at a time. ``chunk_checksum`` (one 64-bit BLAKE2b value per chunk, 0 = not written) is
written after the chunk's values; on resume every chunk with a checksum is read back and
checked, and a chunk whose values do not match (or cannot be read) is computed again.

Safety: the store is created in a temporary directory beside it and renamed into place (a sweep
killed during start-up leaves no store, only a temporary that the next run removes); the
store's root ``zarr.json`` is held with :func:`fcntl.flock` while a sweep writes (a second writer is
refused; the lock goes with the process, so a killed sweep never leaves a stale one); only
regular files and directories are ever replaced (never a FIFO, device or symbolic link).
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import shutil
import stat
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from magswim.errors import ParameterError
from magswim.sweeps.grid import Grid
from magswim.sweeps.storage import (
    FILE_VERSION,
    axis_attrs,
    checksum,
    dataset_attrs,
    is_store,
    variable_specs,
)

#: Checksums per Zarr chunk of ``chunk_checksum`` (each update rewrites one such block, 8 KiB).
CHECKSUM_BLOCK = 1024
#: Zarr's chunk key encodings: ``"nested"`` (its default, ``c/0/0/1``: a directory per index)
#: for a store that is the sweep's result, ``"flat"`` (``c.0.0.1``: every chunk file in its
#: array's directory) for the working store of a NetCDF sweep, which is removed when the file
#: is written: removing a directory costs about 4 ms on a filesystem mounted with ``discard``
#: (the development machine; a file 0.05 ms), so the 2,000 directories of a 200 x 200 grid's
#: nested store took 6-8 s to remove, more than the sweep's compute.
CHUNK_KEYS = {
    "nested": {"name": "default", "separator": "/"},
    "flat": {"name": "default", "separator": "."},
}
#: The file locked while a sweep writes: the store's own root metadata (never rewritten after
#: creation), so the lock needs no file of its own.
LOCK_NAME = "zarr.json"


def _kind(path: Path) -> str | None:
    """``None`` (nothing there), ``"file"``, ``"dir"``, or what else it is (never followed:
    a symbolic link is ``"symbolic link"``, dangling or not)."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return None
    if stat.S_ISLNK(st.st_mode):
        return "symbolic link"
    if stat.S_ISREG(st.st_mode):
        return "file"
    if stat.S_ISDIR(st.st_mode):
        return "dir"
    for test, name in (
        (stat.S_ISFIFO, "FIFO"),
        (stat.S_ISCHR, "character device"),
        (stat.S_ISBLK, "block device"),
        (stat.S_ISSOCK, "socket"),
    ):
        if test(st.st_mode):
            return name
    return "special file"  # pragma: no cover


def check_target(name: str, path: Path, *, want: str, replace: bool) -> str | None:
    """Check that ``path`` may be written as a ``want`` (``"file"`` or ``"dir"``): its parent is
    a writable directory, and what is there (returned) is nothing or of that kind; with
    ``replace``, anything else is refused; without it, the caller decides about an existing
    one."""
    parent = path.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise ParameterError(name, str(path), "a path in an existing, writable directory")
    kind = _kind(path)
    if kind is None or kind == want:
        return kind
    what = "a NetCDF file" if want == "file" else "a sweep store directory"
    if kind == "symbolic link":
        raise ParameterError(name, str(path), f"{what}, not a symbolic link (never replaced)")
    if kind in ("file", "dir"):
        other = "a directory" if kind == "dir" else "a file"
        raise ParameterError(name, str(path), f"{what} (it is {other})")
    raise ParameterError(name, str(path), f"{what} (it is a {kind}: never replaced)")


class Lock:
    """An exclusive :func:`fcntl.flock` on the existing file ``path``, held until
    :meth:`release` or the process ends (so a killed sweep never leaves a stale lock)."""

    def __init__(self, path: Path, *, what: str) -> None:
        self.path = path
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise ParameterError(
                    "out", what, "a store no other sweep is writing", "another sweep holds its lock"
                ) from None
            raise
        self.fd: int | None = fd

    def release(self) -> None:
        if self.fd is not None:
            os.close(self.fd)  # closing the descriptor releases the flock
            self.fd = None


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - another user's process
        return True
    return True


def clean_stale(path: Path) -> int:
    """Remove what killed sweeps left beside ``path`` (``.NAME.tmp-PID``, ``.NAME.old-PID``,
    of processes that are gone, and not locked) and inside it (Zarr's ``*.partial`` files, when
    the caller holds the store's lock). Returns how many were removed."""
    removed = 0
    parent = path.parent
    for pattern in (f".{path.name}.tmp-*", f".{path.name}.old-*"):
        for p in parent.glob(pattern):
            try:
                pid = int(p.name.rsplit("-", 1)[1])
            except ValueError:
                continue
            if pid != os.getpid() and _pid_alive(pid):
                continue
            if p.is_dir() and not p.is_symlink():
                try:
                    lock = Lock(p / LOCK_NAME, what=str(p)) if (p / LOCK_NAME).exists() else None
                except ParameterError:
                    continue  # still held: not stale
                shutil.rmtree(p, ignore_errors=True)
                if lock is not None:
                    lock.release()
            elif _kind(p) == "file":
                p.unlink(missing_ok=True)
            removed += 1
    return removed


def _remove_partials(root: Path) -> int:
    n = 0
    for dirpath, _, files in os.walk(root):
        for f in files:
            if f.endswith(".partial"):
                Path(dirpath, f).unlink(missing_ok=True)
                n += 1
    return n


def stale_start(path: Path) -> bool:
    """Whether a sweep on ``path`` was killed during its start-up (a temporary store is left
    beside it)."""
    return any(path.parent.glob(f".{path.name}.tmp-*"))


class Store:
    """An open, locked sweep store (see the module's description).

    A store may be *claimed* only (:meth:`claim`): its root metadata (the sweep's identity and
    the lock) without any array yet, so that a short NetCDF sweep never imports or writes Zarr;
    :meth:`materialize` adds the arrays. A claimed store holds nothing saved."""

    def __init__(self, path: Path, lock: Lock, grid: Grid | None = None) -> None:
        self.path = path
        self.lock = lock
        try:
            attrs = json.loads((path / LOCK_NAME).read_text())["attributes"]
        except (OSError, ValueError, KeyError, TypeError):
            attrs = {}
        if attrs.get("magswim_sweep_version") != FILE_VERSION:
            lock.release()
            raise ParameterError(
                "out", str(path), f"a magswim sweep store (version {FILE_VERSION})"
            )
        self.attrs = attrs
        self.grid = grid  # of a claimed store: the grid it is for (None when reopened)
        self.claimed = not (path / "chunk_checksum" / "zarr.json").is_file()
        if not self.claimed:
            self._attach()

    def _attach(self) -> None:
        """Open the store's arrays (Zarr is imported here, not before)."""
        import zarr

        root = zarr.open_group(self.path, mode="r+", zarr_format=3)
        axes = str(self.attrs["axes"]).split()
        coords = {a: np.asarray(root[a][:], dtype=float) for a in axes}
        self.grid = Grid(str(self.attrs["mode"]), coords, int(self.attrs["chunk_size"]))
        self.specs = variable_specs(self.grid.mode)
        self.names = list(self.specs)
        self.arrays = {name: root[name] for name in self.names}
        self.checksums = root["chunk_checksum"]
        self.claimed = False

    # -- creation -----------------------------------------------------------------------------
    @classmethod
    def create(
        cls,
        path: Path,
        grid: Grid,
        sweep_id: str,
        options: Mapping[str, object],
        *,
        replace: bool = False,
        keys: str = "nested",
    ) -> Store:
        """A new store at ``path``, built beside it and renamed into place. With ``replace``,
        an existing store (or empty directory) there is replaced (after taking its lock).
        ``keys`` names the chunk key encoding (:data:`CHUNK_KEYS`)."""
        attrs = dataset_attrs(grid, sweep_id, options)
        return cls._place(path, attrs, replace, lambda tmp: _create_arrays(tmp, grid, keys))

    @classmethod
    def claim(
        cls,
        path: Path,
        grid: Grid,
        sweep_id: str,
        options: Mapping[str, object],
        *,
        replace: bool = False,
    ) -> Store:
        """A claimed store at ``path`` (its root metadata only, locked), for ``grid``; its
        arrays come with :meth:`materialize` (flat chunk keys: a NetCDF sweep's working
        store)."""
        store = cls._place(path, dataset_attrs(grid, sweep_id, options), replace, None)
        store.grid = grid
        return store

    def materialize(self) -> None:
        """Add the arrays to a claimed store (every chunk not yet written)."""
        if self.claimed:
            _create_arrays(self.path, self.grid, "flat")  # type: ignore[arg-type]
            self._attach()

    @classmethod
    def _place(cls, path: Path, attrs: dict, replace: bool, build) -> Store:  # noqa: ANN001
        """Build the store in a temporary directory beside ``path`` (its root metadata, then
        ``build(tmp)``), lock it and rename it into place (replacing an old one with
        ``replace``, after taking its lock)."""
        old_lock = None
        if replace and _kind(path) == "dir":
            if any(path.iterdir()) and not is_store(path):
                raise ParameterError(
                    "out", str(path), "a sweep store or an empty directory to replace"
                )
            if (path / LOCK_NAME).exists():
                old_lock = Lock(path / LOCK_NAME, what=str(path))
        tmp = path.parent / f".{path.name}.tmp-{os.getpid()}"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir()
        lock = None
        try:
            root = {"attributes": attrs, "zarr_format": 3, "node_type": "group"}
            (tmp / LOCK_NAME).write_text(json.dumps(root, indent=2))  # what Zarr writes
            if build is not None:
                build(tmp)
            lock = Lock(tmp / LOCK_NAME, what=str(path))  # the root metadata is final
            _rename_into_place(tmp, path, replace)
        except BaseException:
            if lock is not None:
                lock.release()
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        finally:
            if old_lock is not None:
                old_lock.release()
        lock.path = path / LOCK_NAME
        return cls(path, lock)

    @classmethod
    def open(cls, path: Path) -> Store:
        """Open and lock the existing store at ``path`` (its stale temporary files removed)."""
        lock = Lock(path / LOCK_NAME, what=str(path))
        try:
            _remove_partials(path)
            return cls(path, lock)
        except ParameterError:
            raise
        except Exception as exc:
            lock.release()
            raise ParameterError(
                "out", str(path), "a readable magswim sweep store", f"corrupt: {exc}"
            ) from None

    # -- chunks -------------------------------------------------------------------------------
    def write(self, k: int, values: Mapping[str, np.ndarray]) -> None:
        """Write chunk ``k``: its values as their region and its checksum, then ``done``.
        ``done`` last marks the chunk finished, so a chunk marked done always has its checksum
        (a sweep killed before ``done`` leaves a chunk :meth:`verify` computes again)."""
        region = self.grid.chunk(k).region
        value = np.uint64(checksum(values, self.names))
        # the values and the checksum together (one round trip of Zarr's event loop), then done
        write_region(self.arrays, self.names[:-1], region, values, (self.checksums, k, value))
        write_region(self.arrays, self.names[-1:], region, values)

    def commit(self, k: int, value: int) -> None:
        """Record chunk ``k``'s checksum (after its values are on disk)."""
        self.checksums[k] = np.uint64(value)

    def read(self, k: int) -> dict[str, np.ndarray]:
        region = self.grid.chunk(k).region
        return {name: np.asarray(self.arrays[name][region]) for name in self.names}

    def _sums(self, b: int) -> np.ndarray | None:
        """The checksums of block ``b`` (from chunk ``b``), or ``None`` when the block cannot be
        read: it is then reset to zeros (no checksum), so that recording the checksums of its
        recomputed chunks writes a fresh block instead of updating the unreadable one."""
        size = min(CHECKSUM_BLOCK, self.grid.n_chunks - b)
        try:
            return np.asarray(self.checksums[b : b + size], dtype=np.uint64)
        except Exception:  # noqa: BLE001 - corrupt compressed data, a truncated file...
            self.checksums[b : b + size] = np.zeros(size, dtype=np.uint64)  # a whole-block write
            return None

    def _check(self, k: int, expected: int) -> tuple[str, dict[str, np.ndarray] | None]:
        """``"good"`` (with the values), ``"unfinished"`` (a checksum but ``done`` not yet
        written: killed in between) or ``"corrupt"`` (values that do not match or cannot be
        read)."""
        try:
            values = self.read(k)
        except Exception:  # noqa: BLE001 - unreadable chunk (corrupt compressed data)
            return "corrupt", None
        if checksum(values, self.names) == expected:
            return "good", values
        if not np.any(values["done"]):
            return "unfinished", None
        return "corrupt", None

    def verify(self, on_chunk=None) -> tuple[np.ndarray, list[int]]:  # noqa: ANN001
        """Check every chunk that has a checksum: returns the mask of good chunks and the
        numbers of corrupt ones (values that do not match their checksum, or unreadable, or
        in a block of checksums that cannot be read). ``on_chunk(k, values)`` is called with
        every good chunk's values."""
        n = self.grid.n_chunks
        good = np.zeros(n, dtype=bool)
        corrupt: list[int] = []
        for b in range(0, n, CHECKSUM_BLOCK):
            sums = self._sums(b)
            if sums is None:
                corrupt.extend(range(b, min(b + CHECKSUM_BLOCK, n)))
                continue
            for i in np.flatnonzero(sums):
                k = int(b + i)
                state, values = self._check(k, int(sums[i]))
                if state == "good":
                    good[k] = True
                    if on_chunk is not None:
                        on_chunk(k, values)
                elif state == "corrupt":
                    corrupt.append(k)
        return good, corrupt

    def close(self) -> None:
        self.lock.release()


def write_region(arrays, names: list[str], region, values: Mapping[str, np.ndarray],
                 also=None) -> None:  # noqa: ANN001  # fmt: skip
    """Write the variables ``names`` of one chunk's ``values`` into their ``region`` of the
    Zarr ``arrays``, concurrently (on Zarr's own event loop), and ``also`` (``(array, index,
    value)``: the chunk's checksum) with them; they are on disk when it returns. Each chunk
    file is written to a temporary file and renamed by Zarr."""
    import asyncio

    from zarr.core.sync import sync

    async def put() -> None:
        jobs = [arrays[n].async_array.setitem(region, values[n]) for n in names]
        if also is not None:
            jobs.append(also[0].async_array.setitem(also[1], also[2]))
        await asyncio.gather(*jobs)

    sync(put())


_OPEN: dict[str, dict[str, object]] = {}


def write_on_worker(path: str, grid: Grid, k: int, values: Mapping[str, np.ndarray]) -> int:
    """What a worker does with ``write_on_workers``: write chunk ``k`` into the store at ``path``
    (a filesystem the worker shares with the sweep process) and return its checksum, which the
    sweep process records. The store's arrays are opened once per worker process."""
    import zarr

    names = list(variable_specs(grid.mode))
    arrays = _OPEN.get(path)
    if arrays is None:
        root = zarr.open_group(path, mode="r+", zarr_format=3)
        arrays = _OPEN[path] = {n: root[n] for n in names}
    region = grid.chunk(k).region
    write_region(arrays, names[:-1], region, values)
    write_region(arrays, names[-1:], region, values)  # done last: the chunk is finished
    return checksum(values, names)


def _create_arrays(root_path: Path, grid: Grid, keys: str) -> None:
    """Every array of a store of ``grid`` in the group at ``root_path``: the axes (with their
    values), the variables (fill values) and ``chunk_checksum`` (zeros)."""
    import zarr

    root = zarr.open_group(root_path, mode="r+", zarr_format=3)
    for a in grid.axes:
        values = grid.coords[a]
        arr = root.create_array(
            a,
            shape=values.shape,
            chunks=(min(values.size, 1 << 20),),
            dtype="f8",
            fill_value=np.nan,
            dimension_names=[a],
            attributes=axis_attrs(grid.mode, a),
        )
        arr[:] = values
    for name, (dt, fill, attrs) in variable_specs(grid.mode).items():
        root.create_array(
            name,
            shape=grid.shape,
            chunks=grid.chunks_shape,
            dtype=dt,
            fill_value=fill,
            dimension_names=list(grid.axes),
            attributes=_json_attrs(attrs),
            chunk_key_encoding=CHUNK_KEYS[keys],
        )
    root.create_array(
        "chunk_checksum",
        shape=(grid.n_chunks,),
        chunks=(min(grid.n_chunks, CHECKSUM_BLOCK),),
        dtype="u8",
        fill_value=0,
        dimension_names=["chunk"],
        attributes={"long_name": "BLAKE2b-64 checksum of each chunk (0: not written)"},
        chunk_key_encoding=CHUNK_KEYS[keys],
    )


def _rename_into_place(tmp: Path, path: Path, replace: bool) -> None:
    trash = None
    if replace and _kind(path) == "dir":
        trash = path.parent / f".{path.name}.old-{os.getpid()}"
        os.rename(path, trash)
    try:
        os.rename(tmp, path)
    except OSError as exc:
        if exc.errno in (errno.ENOTEMPTY, errno.EEXIST):
            raise ParameterError(
                "out", str(path), "a new store", "another sweep created it meanwhile"
            ) from None
        raise
    if trash is not None:
        shutil.rmtree(trash, ignore_errors=True)


def _json_attrs(attrs: Mapping[str, object]) -> dict[str, object]:
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in attrs.items()}
