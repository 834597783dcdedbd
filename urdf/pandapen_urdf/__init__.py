"""The Panda-with-pen robot description, shipped inside the pandapen wheel."""

from importlib.resources import files
from pathlib import Path

__all__ = ["PANDA_PEN_URDF", "urdf_path"]

PANDA_PEN_URDF = "panda_pen.urdf"


def urdf_path(name: str = PANDA_PEN_URDF) -> Path:
    """Return the path of a URDF file shipped with pandapen.

    Args:
        name: File name inside this package.

    Returns:
        Absolute path to the file, in the checkout or in the installed wheel.
    """
    return Path(str(files(__name__) / name))
