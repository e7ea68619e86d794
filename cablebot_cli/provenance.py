"""What a result file records about how it was made: the versions of the software that computed it."""

import platform
from importlib.metadata import PackageNotFoundError, version

from cablebot_cli import __version__

_RECORDED_PACKAGES = ("numpy", "scipy", "control", "numba", "h5py", "pydantic")


def software_versions() -> dict[str, str]:
    """`version_<name>` → version string, for Python, cablebot and the numerical packages."""
    versions = {"version_python": platform.python_version(), "version_cablebot": __version__}
    for package in _RECORDED_PACKAGES:
        try:
            versions[f"version_{package}"] = version(package)
        except PackageNotFoundError:
            versions[f"version_{package}"] = "not installed"
    return versions
