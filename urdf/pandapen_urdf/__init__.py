"""The Panda-with-pen robot description, shipped inside the pandapen wheel."""

from importlib import metadata
from importlib.resources import files
from pathlib import Path

__all__ = ["PANDA_PEN_URDF", "mesh_package_dir", "urdf_path"]

PANDA_PEN_URDF = "panda_pen.urdf"


def urdf_path(name: str = PANDA_PEN_URDF) -> Path:
    """Return the path of a URDF file shipped with pandapen.

    Args:
        name: File name inside this package.

    Returns:
        Absolute path to the file, in the checkout or in the installed wheel.
    """
    return Path(str(files(__name__) / name))


def mesh_package_dir() -> Path:
    """The folder where ``package://example-robot-data/...`` mesh paths resolve.

    The URDF references example-robot-data's Panda meshes rather than copying them; this
    is the ``share`` folder of the installed example-robot-data distribution.

    Raises:
        FileNotFoundError: If example-robot-data's Panda description is not installed.
    """
    suffix = "example-robot-data/robots/panda_description/urdf/panda.urdf"
    for entry in metadata.files("example-robot-data") or []:
        if str(entry).endswith(suffix):
            return Path(str(entry.locate())).parents[4]
    raise FileNotFoundError(f"example-robot-data's {suffix} is not installed")
