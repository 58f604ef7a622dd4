"""Run configurations: the INI files and `--set` overrides of the rollcd
command (every key: docs/CONFIG.md, or `rollcd config-reference`), parsed,
typed and checked by the C library."""
import ctypes
import os
import tempfile

from rollcd._library import Config as _Config, lib, check

__all__ = ["Config"]

_MESSAGE = 4096


class Config:
    """A rollcd configuration, as `rollcd shear` reads it.

    Config()                              the defaults
    Config("examples/quick.ini")          a file (its keys over the defaults)
    Config(preset="estrada2008")          a preset, then the file if one is given
    Config("run.ini", set={"material.mu_s": 0.4, "shear.strain": 0.5})

    Bad input raises RollcdError with the C side's one-line message, which
    names the file, line and key. `c` is the underlying C structure
    (rcdConfig), for reading any field: config.c.world.mu_s."""

    def __init__(self, path=None, preset=None, set=None, text=None):
        self.c = lib.rcdDefaultConfig()
        if preset:
            self._call(lib.rcdConfig_ApplyPreset, f"preset {preset}", preset.encode())
        if path is not None and text is not None:
            raise ValueError("Config: a path or a text, not both")
        if path is not None:
            self._call(lib.rcdConfig_LoadFile, f"{path}", os.fspath(path).encode())
        if text is not None:
            data = text.encode()
            message = ctypes.create_string_buffer(_MESSAGE)
            status = lib.rcdConfig_LoadString(ctypes.byref(self.c), data, len(data), b"<text>", None, message,
                                              _MESSAGE)
            check(status, "configuration", message)
        for key, value in (set or {}).items():
            self.set(key, value)

    def _call(self, function, what, *arguments):
        message = ctypes.create_string_buffer(_MESSAGE)
        check(function(ctypes.byref(self.c), *arguments, message, _MESSAGE), what, message)

    def set(self, key, value=None):
        """One override, as `--set section.key=value`: set("material.mu_s", 0.4)
        or set("material.mu_s=0.4"). Returns the configuration."""
        assignment = key if value is None else f"{key}={_text(value)}"
        self._call(lib.rcdConfig_Set, "--set", assignment.encode())
        return self

    def validate(self):
        """The cross-key checks `rollcd shear` makes before it starts."""
        self._call(lib.rcdConfig_Validate, "configuration")
        return self

    def text(self):
        """The fully resolved configuration as INI text: every key with its
        value, itself a valid input (what a run folder's config.ini holds)."""
        libc = ctypes.CDLL(None)
        libc.fopen.restype = ctypes.c_void_p
        libc.fopen.argtypes = [ctypes.c_char_p, ctypes.c_char_p]
        libc.fclose.argtypes = [ctypes.c_void_p]
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "config.ini")
            stream = libc.fopen(path.encode(), b"w")
            if not stream:
                raise OSError(f"cannot write {path}")
            status = lib.rcdConfig_Print(ctypes.byref(self.c), stream)
            libc.fclose(stream)
            check(status, "printing the configuration")
            with open(path) as file:
                return file.read()

    def copy(self):
        other = Config.__new__(Config)
        other.c = _Config.from_buffer_copy(self.c)
        return other

    def __repr__(self):
        w = self.c.world
        return (f"<rollcd.Config N={self.c.packing.disk_count} mu_s={w.mu_s:g} mu_r={w.mu_r:g} "
                f"I={self.c.shear.inertial_number:g} strain={self.c.shear.strain:g}>")


def _text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)
